#include "montecarlo.hpp"

#include <openssl/evp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string_view>
#include <thread>
#include <vector>

#include "campaign.hpp"
#include "fcs/config/load.hpp"
#include "fcs/core/metrics.hpp"

namespace fcs::sim {
namespace {

namespace fs = std::filesystem;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
const double kNaN = std::nan("");

// The paper scenario's targets (issue 2, tests/closed_loop/test_paper_scenario.cpp), in deg, s and %.
constexpr double kTargetRmsDeg[3] = {0.5, 0.6, 0.6};
constexpr double kTargetSettleS = 1.0, kTargetOvershootPct = 5.0, kTargetMaxSurfaceDeg = 25.0;
// "Stable": every value finite and no channel's tracking RMS after the noise switch-on above this.
constexpr double kStableRmsDeg = 5.0;

/// The summarized metrics: runs.csv column names, in the order of the table and of kTargets.
/// The roll step's figures are StepMetrics' (its window); roll_settle_before_next_step_s is the
/// former settling figure (noise after the window included), kept to compare, with no target.
constexpr int kMetrics = 8;
constexpr const char* kMetricNames[kMetrics] = {"rms_post_phi_deg", "rms_post_alpha_deg", "rms_post_beta_deg",
                                                "roll_settle_s",    "roll_overshoot_pct", "max_surface_deg",
                                                "roll_iae_deg_s",   "roll_settle_before_next_step_s"};
constexpr double kTargets[kMetrics] = {kTargetRmsDeg[0], kTargetRmsDeg[1], kTargetRmsDeg[2],
                                       kTargetSettleS,   kTargetOvershootPct, kTargetMaxSurfaceDeg,
                                       std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};

constexpr std::string_view kCsvHeader =
    "run,feed,noise_seed,F_CL,F_CD,F_CY,F_Cl,F_Cm,F_Cn,actuator_bias_deg,d1_phi_radps,d1_alpha_radps,"
    "d1_beta_radps,trim_speed_mps,rms_post_phi_deg,rms_post_alpha_deg,rms_post_beta_deg,roll_settle_s,"
    "roll_overshoot_pct,max_surface_deg,roll_iae_deg_s,roll_settle_before_next_step_s,finite,stable,within_targets";
// Columns of kCsvHeader that the summary and merge read.
constexpr std::size_t kCsvColumns = 25, kColRun = 0, kColFeed = 1, kColFirstMetric = 14, kColStable = 23,
                      kColWithinTargets = 24;

/// One run with one feed, reduced to the campaign's metrics.
struct RunResult {
  std::uint64_t index = 0;
  RunDraw draw;
  ControllerFeed feed = ControllerFeed::kEkf;
  double rms_post_deg[3] = {kNaN, kNaN, kNaN};
  double settle_s = kNaN, overshoot_pct = kNaN;  ///< of the first roll step, if the scenario has one
  double iae_deg_s = kNaN, settle_before_next_step_s = kNaN;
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
    r.iae_deg_s = roll->iae_rad_s * kRadToDeg;
    r.settle_before_next_step_s = roll->settle2_before_next_step_s.value_or(std::numeric_limits<double>::infinity());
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

const char* feedName(ControllerFeed f) { return f == ControllerFeed::kEkf ? "ekf_in" : "ekf_out"; }

std::vector<ControllerFeed> feedsOf(const std::string& ekf) {
  std::vector<ControllerFeed> feeds;
  if (ekf != "out") feeds.push_back(ControllerFeed::kEkf);
  if (ekf != "in") feeds.push_back(ControllerFeed::kRaw);
  return feeds;
}

/// Runs [first, first + count), each with every feed, on `jobs` threads; results in (run, feed) order.
std::vector<RunResult> flyRuns(const ClosedLoopConfig& base, const CampaignConfig& ranges, std::uint64_t seed,
                               const std::vector<ControllerFeed>& feeds, std::uint64_t first, std::uint64_t count,
                               unsigned jobs, bool bar) {
  const std::size_t total = static_cast<std::size_t>(count) * feeds.size();
  std::vector<RunResult> results(total);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex error_mutex;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  const auto worker = [&] {
    std::vector<MetricsSample> trace;  // reused by every run of this thread
    trace.reserve(static_cast<std::size_t>(base.scenario.duration_s / base.plant.Ts_s) + 2);
    for (std::size_t i; (i = next.fetch_add(1)) < total;) {
      const std::uint64_t run = first + i / feeds.size();
      try {
        results[i] = flyOne(base, ranges, seed, run, feeds[i % feeds.size()], trace);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        error = "run " + std::to_string(run) + ": " + e.what();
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
  if (bar) {
    drawProgress(done.load(), total, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::fputc('\n', stderr);
  }
  if (!error.empty()) throw std::runtime_error(error);
  return results;
}

/// One runs.csv line, with its newline.
std::string csvRow(const RunResult& r) {
  const AeroScale& s = r.draw.scale;
  char line[1024];
  std::snprintf(line, sizeof line,
                "%llu,%s,%llu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%d,%d\n",
                static_cast<unsigned long long>(r.index), feedName(r.feed),
                static_cast<unsigned long long>(r.draw.noise_seed), s.CL - 1, s.CD - 1, s.CY - 1, s.Cl - 1, s.Cm - 1,
                s.Cn - 1, r.draw.actuator_bias_rad * kRadToDeg, r.draw.disturbance_radps[0], r.draw.disturbance_radps[1],
                r.draw.disturbance_radps[2], r.draw.trim_speed_mps, r.rms_post_deg[0], r.rms_post_deg[1],
                r.rms_post_deg[2], r.settle_s, r.overshoot_pct, r.max_surface_deg, r.iae_deg_s, r.settle_before_next_step_s, r.finite, r.stable,
                r.within_targets);
  return line;
}

/// What the summary reads of one runs.csv row.
struct Row {
  std::uint64_t run = 0;
  ControllerFeed feed = ControllerFeed::kEkf;
  double metric[kMetrics] = {};
  bool stable = false, within_targets = false;
};

/// Parses one runs.csv line (without its newline); `where` (file:line) prefixes any error.
Row parseRow(std::string_view line, const std::string& where) {
  std::vector<std::string_view> f;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    f.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (f.size() != kCsvColumns)
    throw MonteCarloUsageError(where + ": " + std::to_string(f.size()) + " columns, runs.csv rows have " +
                               std::to_string(kCsvColumns));
  const auto bad = [&](std::size_t col, const char* what) {
    return MonteCarloUsageError(where + ": column " + std::to_string(col + 1) + " is '" + std::string(f[col]) +
                                "', expected " + what);
  };
  const auto whole = [&](std::string_view s, auto& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && end == s.data() + s.size() && !s.empty();
  };
  Row r;
  if (!whole(f[kColRun], r.run)) throw bad(kColRun, "a run index");
  if (f[kColFeed] == "ekf_in") r.feed = ControllerFeed::kEkf;
  else if (f[kColFeed] == "ekf_out") r.feed = ControllerFeed::kRaw;
  else throw bad(kColFeed, "ekf_in or ekf_out");
  for (int k = 0; k < kMetrics; ++k)
    if (!whole(f[kColFirstMetric + k], r.metric[k])) throw bad(kColFirstMetric + k, "a number, inf or nan");
  for (auto [col, flag] : {std::pair{kColStable, &r.stable}, std::pair{kColWithinTargets, &r.within_targets}}) {
    if (f[col] != "0" && f[col] != "1") throw bad(col, "0 or 1");
    *flag = f[col] == "1";
  }
  return r;
}

struct Stat {
  double mean = kNaN, p50 = kNaN, p95 = kNaN, worst = kNaN;
  std::size_t n = 0;  ///< finite values summarized
};

/// Mean, median, 95th percentile and worst (largest) of the finite values; an infinite one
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
  s.p50 = v[static_cast<std::size_t>(0.50 * static_cast<double>(v.size() - 1))];
  s.p95 = v[static_cast<std::size_t>(0.95 * static_cast<double>(v.size() - 1))];
  s.worst = any_inf ? std::numeric_limits<double>::infinity() : v.back();
  return s;
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// Everything that determines a campaign's runs, as shard.json records it.
struct CampaignId {
  std::string scenario;
  std::uint64_t seed = 1;
  int runs = 0;
  std::string ekf;
  double duration_s = 0.0;
  std::optional<double> uncertainty;
  std::vector<std::string> params;  ///< --preset's entries then --param, as applied to the config files
  std::string campaign_file;  ///< the ranges file as named on this machine (its content is in the hash)
  std::string hash;

  nlohmann::json json() const {
    return {{"scenario", scenario},
            {"seed", seed},
            {"runs", runs},
            {"ekf", ekf},
            {"duration_s", duration_s},
            {"uncertainty", uncertainty ? nlohmann::json(*uncertainty) : nlohmann::json(nullptr)},
            {"params", params},
            {"campaign_file", campaign_file}};
  }
};

/// summary.json of the rows (in run order) and the summary table on `table`. The campaign and
/// merge both call this with rows parsed from runs.csv text, so both write the same bytes.
nlohmann::json summaryOf(const CampaignId& c, const std::vector<Row>& rows, std::ostream& table) {
  nlohmann::json summary = {{"scenario", c.scenario},
                            {"runs", c.runs},
                            {"seed", c.seed},
                            {"params", c.params},
                            {"campaign_file", c.campaign_file},
                            {"campaign_hash", c.hash}};
  char buf[256];
  for (ControllerFeed feed : feedsOf(c.ekf)) {
    std::vector<const Row*> mine;
    for (const Row& r : rows)
      if (r.feed == feed) mine.push_back(&r);
    const auto share = [&](bool Row::*flag) {
      return static_cast<double>(std::count_if(mine.begin(), mine.end(), [&](const Row* r) { return r->*flag; })) /
             static_cast<double>(std::max<std::size_t>(mine.size(), 1));
    };
    nlohmann::json j = {{"stable_share", share(&Row::stable)}, {"within_targets_share", share(&Row::within_targets)}};
    std::snprintf(buf, sizeof buf, "\n%s: %zu runs, stable %.1f %%, within targets %.1f %%\n",
                  feed == ControllerFeed::kEkf ? "EKF in" : "EKF out", mine.size(), 100 * share(&Row::stable),
                  100 * share(&Row::within_targets));
    table << buf;
    std::snprintf(buf, sizeof buf, "  %-30s %10s %10s %10s %10s %10s\n", "metric", "mean", "p50", "p95", "worst",
                  "target");
    table << buf;
    for (int k = 0; k < kMetrics; ++k) {
      std::vector<double> v;
      for (const Row* r : mine) v.push_back(r->metric[k]);
      const Stat s = summarize(v);
      j[kMetricNames[k]] = {{"mean", number(s.mean)}, {"p50", number(s.p50)}, {"p95", number(s.p95)},
                            {"worst", std::isinf(s.worst) ? nlohmann::json("never") : number(s.worst)},
                            {"target", number(kTargets[k])}, {"n", s.n}};
      char worst[32], target[32];
      if (std::isinf(s.worst)) std::snprintf(worst, sizeof worst, "never");
      else std::snprintf(worst, sizeof worst, "%.3f", s.worst);
      if (std::isnan(kTargets[k])) std::snprintf(target, sizeof target, "-");
      else std::snprintf(target, sizeof target, "%.3g", kTargets[k]);
      std::snprintf(buf, sizeof buf, "  %-30s %10.3f %10.3f %10.3f %10s %10s\n", kMetricNames[k], s.mean, s.p50, s.p95,
                    worst, target);
      table << buf;
    }
    summary[feedName(feed)] = j;
  }
  return summary;
}

/// Writes via a temporary file and a rename, so `path` is either absent/old or complete.
void writeAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  std::ofstream f(tmp, std::ios::binary);
  f << text;
  f.close();
  if (!f) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

std::string fileText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string shortest(double v) {
  char buf[32];
  return {buf, std::to_chars(buf, buf + sizeof buf, v).ptr};
}

/// SHA-256 (OpenSSL) of the canonical text of everything that determines the runs: the options
/// (scenario, seed, total runs, ekf, effective duration, --uncertainty, the overrides), the bytes of the ranges
/// file and of every config file loadConfig reads (by content: a comment edit changes the hash,
/// the safe side). SHA-256 because its value is fixed by a standard (FIPS 180-4), the same on every
/// build, compiler and host, which std::hash is not; OpenSSL is already a dependency (DDS security).
/// --jobs and the shard split are left out: they change no run.
std::string campaignHash(const CampaignId& c, const fs::path& config_dir, const fs::path& ranges_file) {
  std::string text = "fcs montecarlo campaign v1\nscenario " + c.scenario + "\nseed " + std::to_string(c.seed) +
                     "\nruns " + std::to_string(c.runs) + "\nekf " + c.ekf + "\nduration_s " + shortest(c.duration_s) +
                     "\nuncertainty " + (c.uncertainty ? shortest(*c.uncertainty) : "none") + "\n";
  for (const std::string& p : c.params) text += "param " + std::to_string(p.size()) + " " + p + "\n";
  const auto add_file = [&](const std::string& name, const fs::path& path) {
    const std::string content = fileText(path);
    text += "file " + name + " " + std::to_string(content.size()) + "\n" + content + "\n";
  };
  add_file("ranges", ranges_file);  // by content: the path differs from machine to machine
  // The files fcs::config::loadConfig reads (fcs/config/load.hpp).
  for (const char* name : {"airframe.yaml", "actuators.yaml", "plant.yaml", "noise.yaml", "ekf.yaml",
                           "controller.yaml", "failsafe.yaml"})
    add_file(name, config_dir / name);
  add_file("scenarios/" + c.scenario + ".yaml", config_dir / "scenarios" / (c.scenario + ".yaml"));

  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int md_len = 0;
  if (EVP_Digest(text.data(), text.size(), md, &md_len, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 of the campaign failed (OpenSSL EVP_Digest)");
  std::string hex = "sha256:";
  for (unsigned int i = 0; i < md_len; ++i) {
    char b[3];
    std::snprintf(b, sizeof b, "%02x", md[i]);
    hex += b;
  }
  return hex;
}

/// Shard I of N holds runs [first, end) = [floor(I*R/N), floor((I+1)*R/N)).
struct Shard {
  std::uint64_t index = 0, count = 1, first = 0, end = 0;
};

Shard parseShard(const std::string& text, int runs) {
  const std::string allowed = "I/N with whole numbers 0 <= I < N <= --runs (" + std::to_string(runs) + "), e.g. 0/4";
  const std::size_t slash = text.find('/');
  Shard s;
  const auto whole = [](std::string_view part, std::uint64_t& v) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    return ec == std::errc() && end == part.data() + part.size() && !part.empty();
  };
  const std::string_view t = text;
  if (slash == std::string::npos || !whole(t.substr(0, slash), s.index) || !whole(t.substr(slash + 1), s.count))
    throw MonteCarloUsageError("--shard '" + text + "': expected " + allowed);
  if (s.count < 1 || s.count > static_cast<std::uint64_t>(runs))
    throw MonteCarloUsageError("--shard '" + text + "': N = " + std::to_string(s.count) + " must be in 1.." +
                               std::to_string(runs) + " (at most one shard per run of --runs " + std::to_string(runs) +
                               ")");
  if (s.index >= s.count)
    throw MonteCarloUsageError("--shard '" + text + "': I = " + std::to_string(s.index) + " must be in 0.." +
                               std::to_string(s.count - 1) + " for N = " + std::to_string(s.count));
  const auto r = static_cast<std::uint64_t>(runs);
  s.first = s.index * r / s.count;
  s.end = (s.index + 1) * r / s.count;
  return s;
}

/// "3..5", or "3" for a single run; `end` is exclusive.
std::string runRange(std::uint64_t first, std::uint64_t end) {
  return end - first == 1 ? std::to_string(first) : std::to_string(first) + ".." + std::to_string(end - 1);
}

/// A shard directory as merge reads it.
struct ShardDir {
  fs::path dir;
  CampaignId campaign;
  std::uint64_t shard = 0, shards = 1, first = 0, count = 0;
  std::string fcs_version;

  std::string name() const {
    return dir.string() + " (shard " + std::to_string(shard) + "/" + std::to_string(shards) + ", runs " +
           runRange(first, first + count) + ")";
  }
};

ShardDir readShardDir(const fs::path& dir) {
  const fs::path path = dir / "shard.json";
  if (!fs::exists(path))
    throw MonteCarloUsageError(dir.string() + ": no shard.json: not a shard directory, or its shard has not finished "
                                              "(a shard writes shard.json last)");
  ShardDir s;
  s.dir = dir;
  try {
    const nlohmann::json j = nlohmann::json::parse(fileText(path));
    const nlohmann::json& c = j.at("campaign");
    s.campaign.scenario = c.at("scenario").get<std::string>();
    s.campaign.seed = c.at("seed").get<std::uint64_t>();
    s.campaign.runs = c.at("runs").get<int>();
    s.campaign.ekf = c.at("ekf").get<std::string>();
    s.campaign.duration_s = c.at("duration_s").get<double>();
    if (!c.at("uncertainty").is_null()) s.campaign.uncertainty = c.at("uncertainty").get<double>();
    s.campaign.params = c.value("params", std::vector<std::string>{});  // absent: written before overrides existed
    s.campaign.campaign_file = c.at("campaign_file").get<std::string>();
    s.campaign.hash = j.at("campaign_hash").get<std::string>();
    s.shard = j.at("shard").get<std::uint64_t>();
    s.shards = j.at("shards").get<std::uint64_t>();
    s.first = j.at("first_run").get<std::uint64_t>();
    s.count = j.at("run_count").get<std::uint64_t>();
    s.fcs_version = j.at("fcs_version").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw MonteCarloUsageError(path.string() + ": not a shard.json fcs_sim writes: " + e.what());
  }
  if (s.campaign.runs < 1 || s.count < 1 || s.first + s.count > static_cast<std::uint64_t>(s.campaign.runs) ||
      (s.campaign.ekf != "in" && s.campaign.ekf != "out" && s.campaign.ekf != "both"))
    throw MonteCarloUsageError(path.string() + ": runs " + runRange(s.first, s.first + s.count) + " with ekf '" +
                               s.campaign.ekf + "' are not a shard of a " + std::to_string(s.campaign.runs) +
                               "-run campaign");
  return s;
}

/// "seed 8 vs 7, runs 12 vs 10": the recorded options that differ between two shards.
std::string differences(const CampaignId& a, const CampaignId& b) {
  std::string d;
  const nlohmann::json ja = a.json(), jb = b.json();
  for (const auto& [key, value] : ja.items())
    if (key != "campaign_file" && value != jb.at(key))
      d += (d.empty() ? "" : ", ") + key + " " + value.dump() + " vs " + jb.at(key).dump();
  return d.empty() ? "same options: the config files or the ranges file content differ" : d;
}

}  // namespace

int monteCarloCommand(const CommonOptions& common, const MonteCarloOptions& o, std::ostream& out) {
  // Without --shard the campaign is its one shard, 0/1.
  const bool sharded = o.shard.has_value();
  const Shard shard = sharded ? parseShard(*o.shard, o.runs) : Shard{0, 1, 0, static_cast<std::uint64_t>(o.runs)};
  // --uncertainty is applied by the campaign's ranges below, not to the base.
  CommonOptions overrides = common;
  overrides.uncertainty.reset();
  ClosedLoopConfig base = loadSimConfig(overrides, o.scenario);
  if (o.duration_s) base.scenario.duration_s = *o.duration_s;
  const fs::path campaign_file = o.campaign_file.empty() ? common.config_dir / "montecarlo.yaml" : o.campaign_file;
  CampaignConfig ranges = loadCampaign(campaign_file.string());
  if (common.uncertainty) ranges.uncertainty_F = {*common.uncertainty, *common.uncertainty};
  CampaignId id{o.scenario, o.seed, o.runs, o.ekf, base.scenario.duration_s, common.uncertainty,
                configOverrides(common, o.scenario), campaign_file.string(), ""};
  id.hash = campaignHash(id, common.config_dir, campaign_file);

  // Before any run flies: a shard whose --out cannot be made fails at once, not after its runs.
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir))
    throw MonteCarloUsageError("--out " + o.out_dir.string() + ": cannot make it a directory (" +
                               (ec ? ec.message() : std::string("it exists and is not a directory")) + ")");

  const std::vector<ControllerFeed> feeds = feedsOf(o.ekf);
  const std::uint64_t first = shard.first, count = shard.end - shard.first;
  const unsigned jobs = o.jobs > 0 ? static_cast<unsigned>(o.jobs) : std::max(1u, std::thread::hardware_concurrency());
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<RunResult> results =
      flyRuns(base, ranges, o.seed, feeds, first, count, jobs, o.progress && isatty(STDERR_FILENO));
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The summary reads each row back as runs.csv prints it: merge has only the shards' runs.csv,
  // and summarizing the same text is what makes its summary.json the same bytes.
  std::string csv = std::string(kCsvHeader) + "\n";
  std::vector<Row> rows;
  for (const RunResult& r : results) {
    const std::string line = csvRow(r);
    csv += line;
    rows.push_back(parseRow(std::string_view(line).substr(0, line.size() - 1), "runs.csv row"));
  }
  char buf[512];
  if (sharded) {
    std::snprintf(buf, sizeof buf, "\nshard %llu/%llu of a %d-run campaign (%s): runs %s\n",
                  static_cast<unsigned long long>(shard.index), static_cast<unsigned long long>(shard.count), o.runs,
                  id.hash.c_str(), runRange(first, first + count).c_str());
    out << buf;
  }
  const nlohmann::json summary = summaryOf(id, rows, out);

  const std::string dir = o.out_dir.string();
  if (!sharded) {
    writeAtomically(o.out_dir / "runs.csv", csv);
    writeAtomically(o.out_dir / "summary.json", summary.dump(2) + "\n");
    std::snprintf(buf, sizeof buf, "\n%zu runs in %.1f s on %u threads; %s/runs.csv, %s/summary.json\n", results.size(),
                  wall_s, jobs, dir.c_str(), dir.c_str());
    out << buf;
    return 0;
  }
  // shard.json goes last: a shard directory without one is unfinished, and merge refuses it.
  fs::remove(o.out_dir / "shard.json");
  writeAtomically(o.out_dir / "runs.csv", csv);
  const nlohmann::json meta = {{"campaign_hash", id.hash},     {"campaign", id.json()},
                               {"shard", shard.index},        {"shards", shard.count},
                               {"first_run", first},           {"run_count", count},
                               {"fcs_version", FCS_VERSION},   {"jobs", jobs},
                               {"wall_s", wall_s}};
  writeAtomically(o.out_dir / "shard.json", meta.dump(2) + "\n");
  std::snprintf(buf, sizeof buf,
                "\nshard %llu/%llu: runs %s, %zu flights in %.1f s on %u threads; %s/runs.csv, %s/shard.json "
                "(fcs_sim montecarlo merge OUT DIR... joins the shards)\n",
                static_cast<unsigned long long>(shard.index), static_cast<unsigned long long>(shard.count),
                runRange(first, first + count).c_str(), results.size(), wall_s, jobs, dir.c_str(), dir.c_str());
  out << buf;
  return 0;
}

int monteCarloMergeCommand(const fs::path& out_dir, const std::vector<fs::path>& shard_dirs, std::ostream& out) {
  std::vector<ShardDir> shards;
  for (const fs::path& d : shard_dirs) {
    std::error_code ec;
    if (fs::exists(out_dir) && fs::equivalent(out_dir, d, ec))
      throw MonteCarloUsageError("merge: OUT " + out_dir.string() + " is also a shard directory; give another OUT");
    shards.push_back(readShardDir(d));
  }
  const ShardDir& ref = shards.front();
  for (const ShardDir& s : shards) {
    if (s.campaign.hash != ref.campaign.hash)
      throw MonteCarloUsageError("merge: " + s.dir.string() + " is a shard of another campaign: its campaign hash is " +
                                 s.campaign.hash + ", " + ref.dir.string() + "'s is " + ref.campaign.hash + " (" +
                                 differences(s.campaign, ref.campaign) + ")");
    if (s.fcs_version != ref.fcs_version)
      std::cerr << "fcs_sim: warning: " << s.dir.string() << " was flown by fcs " << s.fcs_version << ", "
                << ref.dir.string() << " by fcs " << ref.fcs_version << "\n";
  }

  // Every run 0..R-1 exactly once.
  std::vector<const ShardDir*> by_first;
  for (const ShardDir& s : shards) by_first.push_back(&s);
  std::stable_sort(by_first.begin(), by_first.end(),
                   [](const ShardDir* a, const ShardDir* b) { return a->first < b->first; });
  const auto runs = static_cast<std::uint64_t>(ref.campaign.runs);
  std::vector<std::pair<std::uint64_t, std::uint64_t>> gaps;  // [first, end)
  std::uint64_t covered = 0;
  const ShardDir* last = nullptr;
  for (const ShardDir* s : by_first) {
    if (s->first < covered)
      throw MonteCarloUsageError("merge: run " + std::to_string(s->first) + " is in two shards: " + last->name() +
                                 " and " + s->name() + "; give each shard once");
    if (s->first > covered) gaps.emplace_back(covered, s->first);
    covered = s->first + s->count;
    last = s;
  }
  if (covered < runs) gaps.emplace_back(covered, runs);
  if (!gaps.empty()) {
    std::set<std::uint64_t> splits;  // the N of the shards given: name the shards I/N that hold the gap
    for (const ShardDir& s : shards) splits.insert(s.shards);
    std::string list;
    for (const auto& [lo, hi] : gaps) {
      std::string holders;
      for (std::uint64_t n : splits)
        for (std::uint64_t i = 0; i < n; ++i)
          if (i * runs / n < hi && (i + 1) * runs / n > lo)
            holders += (holders.empty() ? "" : ", ") + std::to_string(i) + "/" + std::to_string(n);
      const bool several = holders.find(',') != std::string::npos;
      list += (list.empty() ? "" : "; ") + runRange(lo, hi) + (several ? " (shards " : " (shard ") + holders +
              " should hold them)";
    }
    throw MonteCarloUsageError("merge: runs missing from the shards given (campaign of " + std::to_string(runs) +
                               " runs): " + list + "; run those shards with the same options and merge again");
  }

  // The rows, in run order, checked against what each shard.json says it holds.
  const std::vector<ControllerFeed> feeds = feedsOf(ref.campaign.ekf);
  std::string csv = std::string(kCsvHeader) + "\n";
  std::vector<Row> rows;
  for (const ShardDir* s : by_first) {
    const fs::path path = s->dir / "runs.csv";
    const std::string text = fileText(path);
    std::istringstream lines(text);
    std::string line;
    if (!std::getline(lines, line) || line != kCsvHeader)
      throw MonteCarloUsageError(path.string() + ": the first line is not the runs.csv header fcs_sim writes");
    const std::uint64_t expected = s->count * feeds.size();
    for (std::uint64_t k = 0; k < expected; ++k) {
      const std::string where = path.string() + ":" + std::to_string(k + 2);
      if (!std::getline(lines, line) || lines.eof())
        throw MonteCarloUsageError(where + ": missing or without its newline; shard.json says it holds runs " +
                                   runRange(s->first, s->first + s->count) + " x " + std::to_string(feeds.size()) +
                                   " feeds = " + std::to_string(expected) + " rows");
      const Row r = parseRow(line, where);
      const std::uint64_t run = s->first + k / feeds.size();
      const ControllerFeed feed = feeds[k % feeds.size()];
      if (r.run != run || r.feed != feed)
        throw MonteCarloUsageError(where + ": expected run " + std::to_string(run) + " " + feedName(feed) + ", got run " +
                                   std::to_string(r.run) + " " + feedName(r.feed));
      rows.push_back(r);
      csv += line + "\n";
    }
    if (lines.peek() != std::char_traits<char>::eof())
      throw MonteCarloUsageError(path.string() + ": more rows than the " + std::to_string(expected) +
                                 " its shard.json accounts for");
  }

  out << "\nmerged " << shards.size() << " shards of a " << runs << "-run campaign (" << ref.campaign.hash << ")\n";
  const nlohmann::json summary = summaryOf(ref.campaign, rows, out);
  fs::create_directories(out_dir);
  writeAtomically(out_dir / "runs.csv", csv);
  writeAtomically(out_dir / "summary.json", summary.dump(2) + "\n");
  out << "\n" << rows.size() << " runs; " << out_dir.string() << "/runs.csv, " << out_dir.string() << "/summary.json\n";
  return 0;
}

}  // namespace fcs::sim
