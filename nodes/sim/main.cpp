// fcs_sim — the in-process wiring of the core components.
//   fcs_sim run --scenario paper --ekf in|out|both --out DIR [--seed N] [--uncertainty F] [--duration S] [--config DIR]
//   (every subcommand but merge: [--preset NAME|FILE] [--param FILE.KEY=VALUE]...)
//   fcs_sim trim --speed V [--uncertainty F] [--config DIR]
//   fcs_sim linearize --speed V [--uncertainty F] [--config DIR]
//   fcs_sim run ... --mcap FILE   (one run, --ekf in|out: also as MCAP on the node set's topics)
//   fcs_sim metrics --ekf-in REC [--ekf-out REC] [--json FILE]   (node-set recordings: CSV dirs or MCAP files)
//   fcs_sim montecarlo --runs N --jobs J --seed S --out DIR [--ekf in|out|both] [--campaign FILE] [--scenario X]
//                      [--duration S] [--shard I/N]   (only runs [floor(I*R/N), floor((I+1)*R/N)) of R)
//   fcs_sim montecarlo merge OUT DIR...   (shard directories -> OUT/summary.json + runs.csv, as one machine writes them)
// Exit codes: 0 success, 1 runtime failure, 2 bad configuration or usage.
#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <vector>

#include "fcs/config/default_dir.hpp"
#include "fcs/config/load.hpp"
#include "montecarlo.hpp"
#ifdef FCS_SIM_MCAP
#include "fcs/mcap/format.hpp"
#endif
#include "sim_commands.hpp"

namespace {

constexpr int kExitUsage = 2;

}  // namespace

int main(int argc, char** argv) {
  using namespace fcs::sim;
  CLI::App app{"fcs_sim: DTIBS + EKF flight control, in-process simulation"};
  app.require_subcommand(1);

  CommonOptions common;
  common.config_dir = fcs::config::defaultConfigDir();
  std::optional<double> uncertainty;
  const auto add_common = [&](CLI::App* sub) {
    sub->add_option("--config", common.config_dir, "config directory")->check(CLI::ExistingDirectory);
    sub->add_option("--uncertainty", uncertainty, "coefficient uncertainty F: plant uses (1+F) x nominal, all groups")
        ->check(CLI::Range(-0.9, 2.0));
    sub->add_option("--preset", common.preset,
                    "NAME (<config>/presets/NAME.yaml) or FILE: a set of parameter overrides, e.g. fast_roll");
    sub->add_option("--param", common.params,
                    "FILE.KEY=VALUE: override a key of config file FILE (e.g. controller.filter1.wn_radps=10), "
                    "checked as the file is; after the preset's; repeatable")
        ->allow_extra_args(false);
  };

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "run a scenario with the EKF in and/or out of the loop");
  add_common(run_cmd);
  run_cmd->add_option("--scenario", run.scenario, "scenario name (config/scenarios/NAME.yaml)");
  run_cmd->add_option("--ekf", run.ekf, "controller fed by the EKF (in), raw measurements (out), or both runs")
      ->check(CLI::IsMember({"in", "out", "both"}));
  run_cmd->add_option("--out", run.out_dir, "output directory for metrics.json and traces")->required();
  run_cmd->add_option("--seed", run.seed, "noise seed (overrides noise.yaml)");
  run_cmd->add_option("--duration", run.duration_s, "simulated seconds (overrides the scenario)")
      ->check(CLI::Range(0.005, 3600.0));
#ifdef FCS_SIM_MCAP
  run_cmd->add_option("--mcap", run.mcap_path, "also write the run as an MCAP recording (the node set's topics and types)");
#endif

  MetricsOptions metrics;
  CLI::App* metrics_cmd = app.add_subcommand("metrics", "score node-set recordings (fcs_record directories)");
  add_common(metrics_cmd);
  metrics_cmd->add_option("--scenario", metrics.scenario, "scenario the recordings flew");
  metrics_cmd->add_option("--ekf-in", metrics.ekf_in_dir, "recording of the EKF-in run (CSV directory or MCAP file)")
      ->check(CLI::ExistingPath);
  metrics_cmd->add_option("--ekf-out", metrics.ekf_out_dir, "recording of the EKF-out run (CSV directory or MCAP file)")
      ->check(CLI::ExistingPath);
  metrics_cmd->add_option("--json", metrics.json_path, "write metrics.json here");

  MonteCarloOptions mc;
  CLI::App* mc_cmd = app.add_subcommand("montecarlo", "many runs over the ranges of config/montecarlo.yaml");
  add_common(mc_cmd);
  mc_cmd->add_option("--scenario", mc.scenario, "scenario name (config/scenarios/NAME.yaml)");
  mc_cmd->add_option("--runs", mc.runs, "number of runs")->check(CLI::Range(1, 1000000));
  mc_cmd->add_option("--jobs", mc.jobs, "threads (0: one per hardware thread)")->check(CLI::Range(0, 256));
  mc_cmd->add_option("--seed", mc.seed, "campaign seed: run i draws from (seed, i)");
  mc_cmd->add_option("--ekf", mc.ekf, "fly each run with the EKF in, out, or both")
      ->check(CLI::IsMember({"in", "out", "both"}));
  // Not ->required(): `montecarlo merge` takes none; checked below.
  mc_cmd->add_option("--out", mc.out_dir,
                     "output directory for summary.json and runs.csv (with --shard: runs.csv and shard.json)");
  mc_cmd->add_option("--campaign", mc.campaign_file, "campaign ranges (default <config>/montecarlo.yaml)");
  mc_cmd->add_option("--duration", mc.duration_s, "simulated seconds per run (overrides the scenario)")
      ->check(CLI::Range(0.005, 3600.0));
  mc_cmd->add_option("--shard", mc.shard, "I/N: fly only shard I (0..N-1) of N, runs [floor(I*R/N), floor((I+1)*R/N))");
  mc_cmd->add_flag("!--no-progress", mc.progress, "no progress bar");
  std::filesystem::path merge_out;
  std::vector<std::filesystem::path> merge_dirs;
  CLI::App* merge_cmd =
      mc_cmd->add_subcommand("merge", "join shard directories into the campaign's summary.json and runs.csv");
  merge_cmd->add_option("OUT", merge_out, "output directory for summary.json and runs.csv")->required();
  merge_cmd->add_option("DIR", merge_dirs, "shard directories (fcs_sim montecarlo --shard I/N --out DIR)")
      ->required()
      ->check(CLI::ExistingDirectory);

  double speed = 22.0;
  CLI::App* trim_cmd = app.add_subcommand("trim", "level trim at a speed, as JSON");
  add_common(trim_cmd);
  trim_cmd->add_option("--speed", speed, "airspeed [m/s]")->required()->check(CLI::Range(5.0, 80.0));
  CLI::App* lin_cmd = app.add_subcommand("linearize", "trim, 12-state A and B, and modes, as JSON");
  add_common(lin_cmd);
  lin_cmd->add_option("--speed", speed, "airspeed [m/s]")->required()->check(CLI::Range(5.0, 80.0));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }
  common.uncertainty = uncertainty;

  try {
    if (run_cmd->parsed()) return runCommand(common, run, std::cout);
    if (metrics_cmd->parsed()) return metricsCommand(common, metrics, std::cout);
    if (merge_cmd->parsed()) {
      // The campaign comes from the shards: an option given with merge would be silently ignored.
      for (const CLI::Option* opt : mc_cmd->get_options())
        if (opt->count() > 0) {
          std::cerr << "fcs_sim: montecarlo merge takes only OUT and shard directories (the campaign comes from "
                       "their shard.json); put "
                    << opt->get_name() << " on the shards' command line instead\n";
          return kExitUsage;
        }
      return monteCarloMergeCommand(merge_out, merge_dirs, std::cout);
    }
    if (mc_cmd->parsed()) {
      if (mc.out_dir.empty()) {
        std::cerr << "fcs_sim: montecarlo: --out DIR is required (or: fcs_sim montecarlo merge OUT DIR...)\n";
        return kExitUsage;
      }
      return monteCarloCommand(common, mc, std::cout);
    }
    if (trim_cmd->parsed()) return trimCommand(common, speed, false, std::cout);
    return trimCommand(common, speed, true, std::cout);
  } catch (const MonteCarloUsageError& e) {
    std::cerr << "fcs_sim: montecarlo: " << e.what() << "\n";
    return kExitUsage;
  } catch (const fcs::config::ConfigError& e) {
    std::cerr << "fcs_sim: " << e.what() << "\n";
    return kExitUsage;
#ifdef FCS_SIM_MCAP
  } catch (const fcs::mcap::FormatError& e) {  // a cut or corrupt recording given to metrics
    std::cerr << "fcs_sim: " << e.what() << "\n";
    return kExitUsage;
#endif
  } catch (const std::exception& e) {
    std::cerr << "fcs_sim: error: " << e.what() << "\n";
    return 1;
  }
}
