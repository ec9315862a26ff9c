#pragma once
// fcs_sim montecarlo: many runs of a scenario over the ranges of
// config/montecarlo.yaml, on J threads; a summary table, JSON and one CSV row per run.
// A campaign can also be split into shards (--shard I/N, one per machine or batch
// task) and the shards' directories merged into the one-machine campaign's files.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim_commands.hpp"

namespace fcs::sim {

/// A bad --shard value or a set of shard directories that cannot be merged: exit code 2.
struct MonteCarloUsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MonteCarloOptions {
  std::string scenario = "paper";
  int runs = 100;
  int jobs = 0;                 ///< 0: one per hardware thread
  std::uint64_t seed = 1;       ///< campaign seed
  std::string ekf = "in";       ///< in, out or both (each run flown with each feed)
  std::filesystem::path out_dir;
  std::filesystem::path campaign_file;  ///< default: <config>/montecarlo.yaml
  std::optional<double> duration_s;
  std::optional<std::string> shard;  ///< "I/N": fly only shard I of N; none: the whole campaign
  bool progress = true;         ///< a progress bar on stderr when it is a terminal
};

/// The whole campaign: writes DIR/summary.json and DIR/runs.csv and prints the summary table.
/// With a shard: writes DIR/runs.csv (its rows only) and DIR/shard.json. Returns the exit code.
int monteCarloCommand(const CommonOptions& common, const MonteCarloOptions& options, std::ostream& out);

/// Joins shard directories into OUT/summary.json and OUT/runs.csv, the same bytes the
/// one-machine campaign writes, and prints its summary table. Returns the exit code.
int monteCarloMergeCommand(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& shard_dirs,
                           std::ostream& out);

}  // namespace fcs::sim
