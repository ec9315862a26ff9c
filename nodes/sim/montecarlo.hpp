#pragma once
// fcs_sim montecarlo: many runs of a scenario over the ranges of
// config/montecarlo.yaml, on J threads; a summary table, JSON and one CSV row per run.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "sim_commands.hpp"

namespace fcs::sim {

struct MonteCarloOptions {
  std::string scenario = "paper";
  int runs = 100;
  int jobs = 0;                 ///< 0: one per hardware thread
  std::uint64_t seed = 1;       ///< campaign seed
  std::string ekf = "in";       ///< in, out or both (each run flown with each feed)
  std::filesystem::path out_dir;
  std::filesystem::path campaign_file;  ///< default: <config>/montecarlo.yaml
  std::optional<double> duration_s;
  bool progress = true;         ///< a progress bar on stderr when it is a terminal
};

/// Writes DIR/summary.json and DIR/runs.csv and prints the summary table. Returns the exit code.
int monteCarloCommand(const CommonOptions& common, const MonteCarloOptions& options, std::ostream& out);

}  // namespace fcs::sim
