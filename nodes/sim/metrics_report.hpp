#pragma once
// The metrics table printed by fcs_sim (and by the node-set demo) and metrics.json.
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "fcs/core/metrics.hpp"

namespace fcs::sim {

/// Runs keyed "ekf_in" / "ekf_out" (either may be missing).
using RunSet = std::map<std::string, RunMetrics>;

struct ReportHeader {
  std::string scenario;
  std::uint64_t seed = 0;
  double uncertainty = 0.0;  ///< F of the CL group (all groups when uniform)
  double duration_s = 0.0;
  double wall_s = 0.0;
};

nlohmann::json runToJson(const RunMetrics& m);
nlohmann::json reportJson(const ReportHeader& header, const RunSet& runs);
void printTable(std::ostream& out, const ReportHeader& header, const RunSet& runs);

}  // namespace fcs::sim
