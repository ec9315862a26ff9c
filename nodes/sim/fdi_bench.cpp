// fcs_fdi_bench: the FDI's campaign figures (docs/fault-tolerance.md "Fault
// detection and isolation"). Fault-free runs over config/montecarlo.yaml's
// ranges: false alarms and each test's peak statistic / threshold (the margin
// the thresholds were chosen with). Fault runs per kind: detection time, the
// channel named, and the worst attitude error with the FDI and without.
//   fcs_fdi_bench [--config DIR] [--free N] [--faults N] [--seed S] [--jobs J]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <string>
#include <cstdio>
#include <thread>
#include <vector>

#include "fcs/config/default_dir.hpp"
#include "fcs/config/load.hpp"
#include "fdi_campaign.hpp"

namespace {

using namespace fcs;
using namespace fcs::sim;

template <class F>
void parallelFor(std::uint64_t n, unsigned jobs, F f) {
  std::atomic<std::uint64_t> next{0};
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < std::max(1u, jobs); ++j)
    pool.emplace_back([&] {
      for (std::uint64_t i = next++; i < n; i = next++) f(i);
    });
  for (auto& t : pool) t.join();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("FDI campaign figures: fault-free false alarms and margins, isolation per fault kind");
  std::string config_dir = config::defaultConfigDir().string();
  int free_runs = 100, fault_runs = 50;
  std::uint64_t seed = 1;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  app.add_option("--config", config_dir, "config directory");
  app.add_option("--free", free_runs, "fault-free runs")->check(CLI::Range(0, 100000));
  app.add_option("--faults", fault_runs, "fault runs per kind")->check(CLI::Range(0, 100000));
  app.add_option("--seed", seed, "campaign seed");
  app.add_option("--jobs", jobs, "threads")->check(CLI::Range(1, 256));
  std::vector<std::string> kinds = {"stuck", "bias", "drift", "delay", "noise"};
  app.add_option("--kinds", kinds, "fault kinds of the fault runs")
      ->check(CLI::IsMember({"stuck", "bias", "drift", "delay", "noise"}));
  CLI11_PARSE(app, argc, argv);

  const ClosedLoopConfig base = config::loadConfig(config_dir);
  const CampaignConfig ranges = loadCampaign(config_dir + "/montecarlo.yaml");

  std::vector<FdiFreeRun> free(static_cast<std::size_t>(free_runs));
  parallelFor(free.size(), jobs, [&](std::uint64_t i) { free[i] = flyFaultFree(base, ranges, seed, i); });
  std::uint64_t alarms = 0, alarm_runs = 0;
  Vec3 peak = Vec3::Zero();
  for (const FdiFreeRun& r : free) {
    alarms += r.isolations;
    alarm_runs += r.isolations > 0;
    peak = peak.cwiseMax(r.peak_ratio);
    if (r.isolations)
      std::printf("false alarm: run %llu, %s %s at %.3f s\n", static_cast<unsigned long long>(r.index),
                  fdiChannelName(r.first_channel), fdiTestName(r.first_cause), r.first_t_s);
  }
  std::printf("fault-free: %d runs, %llu isolations in %llu runs; peak statistic / threshold: cusum %.3f, chi2 %.3f, "
              "delay %.3f\n",
              free_runs, static_cast<unsigned long long>(alarms), static_cast<unsigned long long>(alarm_runs), peak[0],
              peak[1], peak[2]);

  if (fault_runs == 0) return alarms == 0 ? 0 : 1;
  std::printf("\n| fault | runs | detected | channel named right | detect p50 / p95 / max (s) | worst error ratio "
              "FDI/off p50 / p95 / max | worst error FDI / off, max (deg) | false alarms before start |\n"
              "|---|---|---|---|---|---|---|---|\n");
  for (const std::string& name : kinds) {
    const FaultKind kind = name == "stuck"   ? FaultKind::kStuck
                           : name == "bias"  ? FaultKind::kBias
                           : name == "drift" ? FaultKind::kDrift
                           : name == "delay" ? FaultKind::kDelay
                                             : FaultKind::kNoise;
    std::vector<FdiFaultRun> runs(static_cast<std::size_t>(fault_runs));
    parallelFor(runs.size(), jobs, [&](std::uint64_t i) { runs[i] = flyFault(base, ranges, kind, seed, i); });
    int detected = 0, right = 0, early = 0;
    int per_runs[5] = {}, per_right[5] = {};
    std::vector<double> detect, ratio;
    double worst_fdi = 0, worst_off = 0;
    for (const FdiFaultRun& r : runs) {
      early += r.false_alarm;
      if (r.detect_s >= 0 && !r.false_alarm) {
        ++detected;
        detect.push_back(r.detect_s);
      }
      right += !r.false_alarm && r.named_channel == r.channel;
      ++per_runs[r.channel];
      per_right[r.channel] += !r.false_alarm && r.named_channel == r.channel;
      ratio.push_back(r.worst_err_fdi_deg / std::max(1e-9, r.worst_err_off_deg));
      worst_fdi = std::max(worst_fdi, r.worst_err_fdi_deg);
      worst_off = std::max(worst_off, r.worst_err_off_deg);
    }
    std::printf("| %s | %d | %d | %.1f %% | %.3f / %.3f / %.3f | %.2f / %.2f / %.2f | %.2f / %.2f | %d |\n",
                faultKindName(kind), fault_runs, detected, 100.0 * right / fault_runs, percentile(detect, 0.5),
                percentile(detect, 0.95), percentile(detect, 1.0), percentile(ratio, 0.5), percentile(ratio, 0.95),
                percentile(ratio, 1.0), worst_fdi, worst_off, early);
    std::printf("|   per channel (named right / runs) | alpha %d/%d | beta %d/%d | p %d/%d | q %d/%d | r %d/%d |\n",
                per_right[0], per_runs[0], per_right[1], per_runs[1], per_right[2], per_runs[2], per_right[3],
                per_runs[3], per_right[4], per_runs[4]);
  }
  return 0;
}
