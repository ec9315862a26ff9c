#pragma once
// `mcap recover` for our files: a file cut by a crash (no summary, maybe half a chunk at
// the end) is stream-read up to the last complete chunk, and everything read is written
// again as a complete, indexed file.
#include <cstdint>
#include <filesystem>
#include <string>

#include "fcs/mcap/writer.hpp"

namespace fcs::mcap {

struct RecoverResult {
  std::uint64_t messages = 0, chunks = 0;
  bool was_complete = false;     ///< the input had its Footer (nothing was lost)
  std::uint64_t stop_offset = 0; ///< else: where reading stopped ...
  std::string problem;           ///< ... and why
};

/// Throws std::runtime_error when `in` cannot be read or `out` written, and FormatError
/// when `in` is not MCAP at all (no magic, no Header).
RecoverResult recover(const std::filesystem::path& in, const std::filesystem::path& out, const WriterOptions& options);

}  // namespace fcs::mcap
