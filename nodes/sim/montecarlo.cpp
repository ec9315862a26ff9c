#include "montecarlo.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "campaign.hpp"
#include "fcs/config/load.hpp"
#include "fcs/core/metrics.hpp"

namespace fcs::sim {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
const double kNaN = std::nan("");

// The paper scenario's targets (issue 2, tests/closed_loop/test_paper_scenario.cpp), in deg, s and %.
constexpr double kTargetRmsDeg[3] = {0.5, 0.6, 0.6};
constexpr double kTargetSettleS = 1.0, kTargetOvershootPct = 5.0, kTargetMaxSurfaceDeg = 25.0;
// "Stable": every value finite and no channel's tracking RMS after the noise switch-on above this.
constexpr double kStableRmsDeg = 5.0;

/// One run with one feed, reduced to the campaign's metrics.
struct RunResult {
  std::uint64_t index = 0;
  RunDraw draw;
  ControllerFeed feed = ControllerFeed::kEkf;
  double rms_post_deg[3] = {kNaN, kNaN, kNaN};
  double settle_s = kNaN, overshoot_pct = kNaN;  ///< of the first roll step, if the scenario has one
  double max_surface_deg = kNaN;
  bool finite = false, stable = false, within_targets = false;
};

RunResult flyOne(const ClosedLoopConfig& base, const CampaignConfig& campaign, std::uint64_t seed, std::uint64_t index,
                 ControllerFeed feed, std::vector<MetricsSample>& trace) {
  RunResult r;
  r.index = index;
  r.draw = drawRun(campaign, seed, index);
  r.feed = feed;
  ClosedLoopConfig cfg = applyDraw(base, r.draw);
  cfg.feed = feed;
  ClosedLoop loop(cfg);
  trace.clear();
  while (!loop.done()) trace.push_back(metricsSample(loop.step()));
  const RunMetrics m = computeMetrics(trace, metricsConfig(cfg));
  for (int c = 0; c < 3; ++c) r.rms_post_deg[c] = m.tracking_post[c].rms * kRadToDeg;
  r.max_surface_deg = m.max_abs_surface_rad * kRadToDeg;
  const auto roll = std::find_if(m.steps.begin(), m.steps.end(), [](const StepMetrics& s) { return s.channel == 0; });
  if (roll != m.steps.end()) {
    r.settle_s = roll->settle2_s.value_or(std::numeric_limits<double>::infinity());
    r.overshoot_pct = roll->overshoot_pct;
  }
  r.finite = m.finite;
  r.stable = m.finite && std::all_of(std::begin(r.rms_post_deg), std::end(r.rms_post_deg),
                                     [](double v) { return std::isfinite(v) && v < kStableRmsDeg; });
  r.within_targets = r.stable && r.max_surface_deg <= kTargetMaxSurfaceDeg &&
                     (roll == m.steps.end() || (r.settle_s <= kTargetSettleS && r.overshoot_pct <= kTargetOvershootPct));
  for (int c = 0; c < 3; ++c) r.within_targets = r.within_targets && r.rms_post_deg[c] <= kTargetRmsDeg[c];
  return r;
}

/// "[#########           ] 450/1000  21.3 s" on stderr, redrawn in place.
void drawProgress(std::size_t done, std::size_t total, double elapsed_s) {
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(kWidth * done / std::max<std::size_t>(total, 1));
  std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu  %.1f s", filled, "##############################", kWidth - filled, "",
               done, total, elapsed_s);
  std::fflush(stderr);
}

struct Stat {
  double mean = kNaN, p95 = kNaN, worst = kNaN;
  std::size_t n = 0;  ///< finite values summarized
};

/// Mean, 95th percentile and worst (largest) of the finite values; an infinite one
/// (a step that never settled) makes the worst infinite.
Stat summarize(std::vector<double> v) {
  Stat s;
  const bool any_inf = std::any_of(v.begin(), v.end(), [](double x) { return std::isinf(x); });
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.n = v.size();
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  s.p95 = v[static_cast<std::size_t>(0.95 * static_cast<double>(v.size() - 1))];
  s.worst = any_inf ? std::numeric_limits<double>::infinity() : v.back();
  return s;
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

const char* feedName(ControllerFeed f) { return f == ControllerFeed::kEkf ? "ekf_in" : "ekf_out"; }

}  // namespace

int monteCarloCommand(const CommonOptions& common, const MonteCarloOptions& o, std::ostream& out) {
  ClosedLoopConfig base = config::loadConfig(common.config_dir, o.scenario);
  if (o.duration_s) base.scenario.duration_s = *o.duration_s;
  const std::filesystem::path campaign_file =
      o.campaign_file.empty() ? common.config_dir / "montecarlo.yaml" : o.campaign_file;
  CampaignConfig campaign = loadCampaign(campaign_file.string());
  if (common.uncertainty) campaign.uncertainty_F = {*common.uncertainty, *common.uncertainty};

  std::vector<ControllerFeed> feeds;
  if (o.ekf != "out") feeds.push_back(ControllerFeed::kEkf);
  if (o.ekf != "in") feeds.push_back(ControllerFeed::kRaw);
  const std::size_t total = static_cast<std::size_t>(o.runs) * feeds.size();
  std::vector<RunResult> results(total);
  const unsigned jobs = o.jobs > 0 ? static_cast<unsigned>(o.jobs) : std::max(1u, std::thread::hardware_concurrency());
  const bool bar = o.progress && isatty(STDERR_FILENO);

  std::atomic<std::size_t> next{0}, done{0};
  std::mutex error_mutex;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  const auto worker = [&] {
    std::vector<MetricsSample> trace;  // reused by every run of this thread
    trace.reserve(static_cast<std::size_t>(base.scenario.duration_s / base.plant.Ts_s) + 2);
    for (std::size_t i; (i = next.fetch_add(1)) < total;) {
      try {
        results[i] = flyOne(base, campaign, o.seed, i / feeds.size(), feeds[i % feeds.size()], trace);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        error = "run " + std::to_string(i / feeds.size()) + ": " + e.what();
        next.store(total);
      }
      done.fetch_add(1);
    }
  };
  std::vector<std::thread> threads;
  for (unsigned j = 0; j < jobs; ++j) threads.emplace_back(worker);
  while (bar && done.load() < total && error.empty()) {
    drawProgress(done.load(), total, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (std::thread& t : threads) t.join();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (bar) {
    drawProgress(done.load(), total, wall_s);
    std::fputc('\n', stderr);
  }
  if (!error.empty()) throw std::runtime_error(error);

  std::filesystem::create_directories(o.out_dir);
  std::ofstream csv(o.out_dir / "runs.csv");
  csv << "run,feed,noise_seed,F_CL,F_CD,F_CY,F_Cl,F_Cm,F_Cn,actuator_bias_deg,d1_phi_radps,d1_alpha_radps,"
         "d1_beta_radps,trim_speed_mps,rms_post_phi_deg,rms_post_alpha_deg,rms_post_beta_deg,roll_settle_s,"
         "roll_overshoot_pct,max_surface_deg,finite,stable,within_targets\n";
  char line[1024];
  for (const RunResult& r : results) {
    const AeroScale& s = r.draw.scale;
    std::snprintf(line, sizeof line,
                  "%llu,%s,%llu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%d,%d\n",
                  static_cast<unsigned long long>(r.index), feedName(r.feed),
                  static_cast<unsigned long long>(r.draw.noise_seed), s.CL - 1, s.CD - 1, s.CY - 1, s.Cl - 1, s.Cm - 1,
                  s.Cn - 1, r.draw.actuator_bias_rad * kRadToDeg, r.draw.disturbance_radps[0],
                  r.draw.disturbance_radps[1], r.draw.disturbance_radps[2], r.draw.trim_speed_mps, r.rms_post_deg[0],
                  r.rms_post_deg[1], r.rms_post_deg[2], r.settle_s, r.overshoot_pct, r.max_surface_deg, r.finite,
                  r.stable, r.within_targets);
    csv << line;
  }

  nlohmann::json summary = {{"scenario", o.scenario},
                            {"runs", o.runs},
                            {"seed", o.seed},
                            {"jobs", jobs},
                            {"wall_s", wall_s},
                            {"campaign_file", campaign_file.string()}};
  const std::vector<std::pair<const char*, std::function<double(const RunResult&)>>> metrics{
      {"rms_post_phi_deg", [](const RunResult& r) { return r.rms_post_deg[0]; }},
      {"rms_post_alpha_deg", [](const RunResult& r) { return r.rms_post_deg[1]; }},
      {"rms_post_beta_deg", [](const RunResult& r) { return r.rms_post_deg[2]; }},
      {"roll_settle_s", [](const RunResult& r) { return r.settle_s; }},
      {"roll_overshoot_pct", [](const RunResult& r) { return r.overshoot_pct; }},
      {"max_surface_deg", [](const RunResult& r) { return r.max_surface_deg; }},
  };
  const double targets[] = {kTargetRmsDeg[0], kTargetRmsDeg[1], kTargetRmsDeg[2], kTargetSettleS, kTargetOvershootPct,
                            kTargetMaxSurfaceDeg};
  char buf[256];
  for (ControllerFeed feed : feeds) {
    std::vector<const RunResult*> mine;
    for (const RunResult& r : results)
      if (r.feed == feed) mine.push_back(&r);
    const auto share = [&](bool RunResult::*flag) {
      return static_cast<double>(std::count_if(mine.begin(), mine.end(), [&](const RunResult* r) { return r->*flag; })) /
             static_cast<double>(std::max<std::size_t>(mine.size(), 1));
    };
    nlohmann::json j = {{"stable_share", share(&RunResult::stable)},
                        {"within_targets_share", share(&RunResult::within_targets)}};
    std::snprintf(buf, sizeof buf, "\n%s: %zu runs, stable %.1f %%, within targets %.1f %%\n",
                  feed == ControllerFeed::kEkf ? "EKF in" : "EKF out", mine.size(), 100 * share(&RunResult::stable),
                  100 * share(&RunResult::within_targets));
    out << buf;
    std::snprintf(buf, sizeof buf, "  %-22s %10s %10s %10s %10s\n", "metric", "mean", "p95", "worst", "target");
    out << buf;
    for (std::size_t k = 0; k < metrics.size(); ++k) {
      std::vector<double> v;
      for (const RunResult* r : mine) v.push_back(metrics[k].second(*r));
      const Stat s = summarize(v);
      j[metrics[k].first] = {{"mean", number(s.mean)}, {"p95", number(s.p95)},
                             {"worst", std::isinf(s.worst) ? nlohmann::json("never") : number(s.worst)},
                             {"target", targets[k]}, {"n", s.n}};
      char worst[32];
      if (std::isinf(s.worst)) std::snprintf(worst, sizeof worst, "never");
      else std::snprintf(worst, sizeof worst, "%.3f", s.worst);
      std::snprintf(buf, sizeof buf, "  %-22s %10.3f %10.3f %10s %10.3g\n", metrics[k].first, s.mean, s.p95, worst,
                    targets[k]);
      out << buf;
    }
    summary[feedName(feed)] = j;
  }
  std::ofstream(o.out_dir / "summary.json") << summary.dump(2) << "\n";
  std::snprintf(buf, sizeof buf, "\n%zu runs in %.1f s on %u threads; %s/runs.csv, %s/summary.json\n", total, wall_s,
                jobs, o.out_dir.string().c_str(), o.out_dir.string().c_str());
  out << buf;
  return 0;
}

}  // namespace fcs::sim
