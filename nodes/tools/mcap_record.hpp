#pragma once
// fcs_record --format mcap: every topic's samples, as received, to DIR/run.mcap
// (schema encoding omgidl, message encoding cdr; docs in record.cpp).
#include <cstdint>
#include <filesystem>
#include <string>

#include "fcs/mcap/split_writer.hpp"
#include "fcs/runtime/node.hpp"

namespace fcs::tools {

struct McapRecordOptions {
  mcap::WriterOptions writer;
  mcap::SplitOptions split;
};

/// The recording's first file in `dir` (DIR/run.mcap, or DIR/run-000.mcap when split).
std::filesystem::path mcapFirstFile(const std::filesystem::path& dir, const mcap::SplitOptions& split);

/// Records into `part_dir` until stopped or until every topic with a writer has `count`
/// samples. A restarted recorder (restart N > 0) first writes part_dir/gap.txt with the
/// last steps of `previous_part`. Returns the exit code.
int recordMcap(runtime::NodeContext& ctx, const std::filesystem::path& part_dir, int restart,
               const std::filesystem::path& previous_part, const McapRecordOptions& options, long long count);

/// fcs_record recover IN OUT [--compression C] [--chunk-size B]: returns the exit code.
int recoverCommand(int argc, char** argv);

}  // namespace fcs::tools
