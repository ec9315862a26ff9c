#pragma once
// Reads an fcs_record directory back into metrics rows, joined by step index,
// so a node-set run is scored by exactly the code that scores fcs_sim.
#include <filesystem>
#include <vector>

#include "fcs/core/metrics.hpp"

namespace fcs::sim {

/// Rows for every step present in all of plant_truth, controller_status,
/// reference, sensors_measured and estimate; throws naming the file and line
/// of anything unreadable.
std::vector<MetricsSample> readRecording(const std::filesystem::path& dir);

}  // namespace fcs::sim
