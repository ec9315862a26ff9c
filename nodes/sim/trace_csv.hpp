#pragma once
// Per-sample CSV trace of a closed-loop run, doubles written losslessly (std::to_chars, shortest round trip).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "fcs/core/closed_loop.hpp"

namespace fcs::sim {

class TraceCsvWriter {
 public:
  /// Opens (truncates) the file and writes the header; throws std::runtime_error on failure.
  explicit TraceCsvWriter(const std::filesystem::path& path);
  ~TraceCsvWriter();
  TraceCsvWriter(const TraceCsvWriter&) = delete;
  TraceCsvWriter& operator=(const TraceCsvWriter&) = delete;

  void write(const ClosedLoopSample& s);
  /// Flushes and closes; throws if any write failed.
  void close();

  static const char* header();

 private:
  static constexpr std::size_t kBufferBytes = std::size_t{1} << 20;
  std::filesystem::path path_;
  std::unique_ptr<char[]> buffer_;  // the FILE's buffer: outlives file_ (declared before it)
  std::FILE* file_ = nullptr;
};

}  // namespace fcs::sim
