#pragma once
// The subcommands of fcs_sim.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "fcs/core/closed_loop.hpp"

namespace fcs::sim {

struct CommonOptions {
  std::filesystem::path config_dir;
  std::optional<double> uncertainty;  ///< overrides every coefficient group's F
  std::string preset;                 ///< --preset NAME|FILE (fcs/config/preset.hpp); empty: none
  std::vector<std::string> params;    ///< --param FILE.KEY=VALUE, after the preset's (a later one wins)
};

/// The overrides of `common` in the order they apply: the preset's entries, then --param.
std::vector<std::string> configOverrides(const CommonOptions& common, const std::string& scenario);

/// The config directory with the overrides and --uncertainty applied, as every subcommand flies it.
ClosedLoopConfig loadSimConfig(const CommonOptions& common, const std::string& scenario);

struct RunOptions {
  std::string scenario = "paper";
  std::string ekf = "both";
  std::filesystem::path out_dir;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration_s;
  /// --mcap FILE (builds with the DDS types): the run as an MCAP recording too (one run: --ekf in or out).
  std::filesystem::path mcap_path;
};

/// Runs the scenario, prints the metrics table, writes DIR/metrics.json and
/// DIR/trace_ekf_in.csv / trace_ekf_out.csv. Returns the exit code.
int runCommand(const CommonOptions& common, const RunOptions& run, std::ostream& out);

struct MetricsOptions {
  std::string scenario = "paper";
  std::filesystem::path ekf_in_dir, ekf_out_dir;  ///< fcs_record directories or MCAP files (either may be empty)
  std::filesystem::path json_path;                ///< metrics.json to write (optional)
};

/// Scores node-set recordings with the same metrics and table as `run`.
int metricsCommand(const CommonOptions& common, const MetricsOptions& options, std::ostream& out);

/// Prints {"trim": ...} or, with linearize, also "modes", "A" and "B" as JSON.
int trimCommand(const CommonOptions& common, double speed_mps, bool linearize, std::ostream& out);

}  // namespace fcs::sim
