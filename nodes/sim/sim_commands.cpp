#include "sim_commands.hpp"

#include <chrono>
#include <fstream>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fcs/config/load.hpp"
#include "fcs/config/preset.hpp"
#include "fcs/core/metrics.hpp"
#include "metrics_report.hpp"
#include "recording.hpp"
#include "trace_csv.hpp"
#ifdef FCS_SIM_MCAP
#include "mcap_run.hpp"
#include "recording_mcap.hpp"
#endif

namespace fcs::sim {
namespace {


RunMetrics runOnce(const ClosedLoopConfig& cfg, const std::filesystem::path& trace_path,
                   [[maybe_unused]] const std::filesystem::path& mcap_path) {
  ClosedLoop loop(cfg);
  TraceCsvWriter csv(trace_path);
#ifdef FCS_SIM_MCAP
  std::unique_ptr<McapRunWriter> mcap;
  if (!mcap_path.empty()) mcap = std::make_unique<McapRunWriter>(mcap_path, mcap::WriterOptions{});
#endif
  std::vector<MetricsSample> trace;
  trace.reserve(static_cast<std::size_t>(loop.totalSteps()));
  while (!loop.done()) {
    const ClosedLoopSample& s = loop.step();
    csv.write(s);
#ifdef FCS_SIM_MCAP
    if (mcap) mcap->write(s);
#endif
    trace.push_back(metricsSample(s));
  }
  csv.close();
#ifdef FCS_SIM_MCAP
  if (mcap) mcap->close();
#endif
  return computeMetrics(trace, metricsConfig(cfg));
}

nlohmann::json modeJson(const Mode& m) { return {{"re", m.re}, {"im", m.im}, {"wn", m.wn}, {"zeta", m.zeta}}; }

}  // namespace

std::vector<std::string> configOverrides(const CommonOptions& common, const std::string& scenario) {
  std::vector<std::string> params;
  if (!common.preset.empty())
    params = config::loadPreset(config::presetPath(common.preset, common.config_dir), common.config_dir, scenario).params;
  params.insert(params.end(), common.params.begin(), common.params.end());
  return params;
}

ClosedLoopConfig loadSimConfig(const CommonOptions& common, const std::string& scenario) {
  ClosedLoopConfig c =
      config::loadFiles(common.config_dir, scenario, config::configFiles(), configOverrides(common, scenario));
  if (common.uncertainty) c.plant.scale = AeroScale::uniform(*common.uncertainty);
  return c;
}

int runCommand(const CommonOptions& common, const RunOptions& run, std::ostream& out) {
  if (!run.mcap_path.empty() && run.ekf == "both")
    throw config::ConfigError("--mcap", "", "one MCAP file holds one run: give --ekf in or --ekf out with it");
  ClosedLoopConfig base = loadSimConfig(common, run.scenario);
  if (run.seed) base.noise.seed = *run.seed;
  if (run.duration_s) base.scenario.duration_s = *run.duration_s;

  std::filesystem::create_directories(run.out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  // The runs share nothing (each its ClosedLoop, its RNG, its trace file), so --ekf both
  // flies them on two threads: each writes its 24,000-row trace while the other flies.
  std::vector<std::pair<std::string, std::future<RunMetrics>>> flying;
  for (const auto& [name, feed] : {std::pair{"ekf_in", ControllerFeed::kEkf}, std::pair{"ekf_out", ControllerFeed::kRaw}}) {
    if (run.ekf != "both" && run.ekf != (feed == ControllerFeed::kEkf ? "in" : "out")) continue;
    ClosedLoopConfig c = base;
    c.feed = feed;
    flying.emplace_back(name, std::async(std::launch::async, runOnce, c, run.out_dir / ("trace_" + std::string(name) + ".csv"),
                                         run.mcap_path));
  }
  RunSet runs;
  for (auto& [name, metrics] : flying) runs[name] = metrics.get();  // (rethrows a run's error)
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const ReportHeader header{run.scenario, base.noise.seed, base.plant.scale.CL - 1.0, base.scenario.duration_s, wall_s};
  printTable(out, header, runs);
  const std::filesystem::path json_path = run.out_dir / "metrics.json";
  std::ofstream json(json_path);
  json << reportJson(header, runs).dump(2) << "\n";
  if (!json) throw std::runtime_error("cannot write " + json_path.string());
  out << "\nwrote " << json_path.string() << " and the traces in " << run.out_dir.string() << "\n";
  return 0;
}

int metricsCommand(const CommonOptions& common, const MetricsOptions& o, std::ostream& out) {
  const ClosedLoopConfig c = loadSimConfig(common, o.scenario);
  RunSet runs;
  std::size_t rows = 0;
  for (const auto& [name, dir] : {std::pair{"ekf_in", o.ekf_in_dir}, std::pair{"ekf_out", o.ekf_out_dir}}) {
    if (dir.empty()) continue;
#ifdef FCS_SIM_MCAP
    const std::vector<MetricsSample> trace = isMcapRecording(dir) ? readMcapRecording(dir) : readRecording(dir);
#else
    const std::vector<MetricsSample> trace = readRecording(dir);
#endif
    if (trace.empty()) throw std::runtime_error("no complete step in the recording " + dir.string());
    rows = trace.size();
    runs[name] = computeMetrics(trace, metricsConfig(c));
  }
  const ReportHeader header{o.scenario + " (node set recording)", c.noise.seed, c.plant.scale.CL - 1.0,
                            static_cast<double>(rows) * c.plant.Ts_s, 0.0};
  printTable(out, header, runs);
  if (!o.json_path.empty()) {
    std::ofstream json(o.json_path);
    json << reportJson(header, runs).dump(2) << "\n";
    if (!json) throw std::runtime_error("cannot write " + o.json_path.string());
  }
  return 0;
}

int trimCommand(const CommonOptions& common, double speed_mps, bool with_linearization, std::ostream& out) {
  const ClosedLoopConfig c = loadSimConfig(common, "paper");
  const Airframe airframe(c.plant.airframe, c.plant.scale);
  const TrimResult t = trimLevel(airframe, {speed_mps, c.scenario.trim.h_m});
  if (!t.converged) throw std::runtime_error("trim did not converge at " + std::to_string(speed_mps) + " m/s");
  nlohmann::json j;
  j["trim"] = {{"V", t.V_mps},
               {"alpha_deg", rad2deg(t.alpha_rad)},
               {"theta_deg", rad2deg(t.theta_rad)},
               {"de_deg", rad2deg(t.surface_rad[surf::kElevator])},
               {"da_deg", rad2deg(t.surface_rad[surf::kAileron])},
               {"dr_deg", rad2deg(t.surface_rad[surf::kRudder])},
               {"T_N", t.thrust_N},
               {"residual", t.residual}};
  if (with_linearization) {
    const Linearization lin = linearize(airframe, t);
    const Modes m = classifyModes(lin.A);
    j["modes"] = {{"short_period", modeJson(m.short_period)},
                  {"phugoid", modeJson(m.phugoid)},
                  {"roll", modeJson(m.roll)},
                  {"dutch_roll", modeJson(m.dutch_roll)},
                  {"spiral", modeJson(m.spiral)}};
    j["states"] = {"pn", "pe", "pd", "u", "v", "w", "phi", "theta", "psi", "p", "q", "r"};
    j["inputs"] = {"da", "de", "dr"};
    for (int r = 0; r < 12; ++r) {
      std::vector<double> a(12), b(3);
      for (int k = 0; k < 12; ++k) a[static_cast<std::size_t>(k)] = lin.A(r, k);
      for (int k = 0; k < 3; ++k) b[static_cast<std::size_t>(k)] = lin.B(r, k);
      j["A"].push_back(a);
      j["B"].push_back(b);
    }
  }
  out << j.dump(2) << "\n";
  return 0;
}

}  // namespace fcs::sim
