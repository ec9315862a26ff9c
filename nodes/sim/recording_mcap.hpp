#pragma once
// fcs_sim metrics of an MCAP recording (fcs_record --format mcap, fcs_sim run --mcap): the
// same rows readRecording gives for a CSV directory, decoded from the CDR samples.
#include <filesystem>
#include <vector>

#include "fcs/core/metrics.hpp"

namespace fcs::sim {

/// Whether `path` is an MCAP recording: an MCAP file, or a directory with run.mcap and no CSV.
bool isMcapRecording(const std::filesystem::path& path);
/// Rows for every step present in all of fcs/plant/truth, fcs/controller/status,
/// fcs/reference, fcs/sensors/measured and fcs/estimate; throws mcap::FormatError
/// ("FILE: byte OFFSET: what", main: exit 2) for a cut or corrupt file.
std::vector<MetricsSample> readMcapRecording(const std::filesystem::path& path);

}  // namespace fcs::sim
