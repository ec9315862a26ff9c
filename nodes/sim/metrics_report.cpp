#include "metrics_report.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

namespace fcs::sim {
namespace {

const char* const kChannel[3] = {"phi", "alpha", "beta"};
const char* const kState[5] = {"alpha", "beta", "p", "q", "r"};
const char* const kSurface[3] = {"da", "de", "dr"};

nlohmann::json optionalJson(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string fmtOpt(const std::optional<double>& v) { return v ? fmt("%.3f", *v) : "never"; }

}  // namespace

// metrics.json, one run: tracking_deg.{phi,alpha,beta}.{pre12,post12}.{mean_abs,rms};
// steps[]: channel, t, delta_deg, and over the step's window (fcs/core/metrics.hpp StepMetrics:
// until the next step on the channel, the noise switch-on or 3 s, whichever is first) window_s,
// rise_s, settle2_s (null: never inside the 2 % band for the rest of the window), overshoot_pct,
// iae_deg_s, rate_limited_s (until settled); the former figures, until the next step with the
// noise, settle2_before_next_step_s (last entry into the band; null: never) and
// overshoot_before_next_step_pct; estimation_rms_post12, surface_std_post12_deg, servo_rate_rms_post12_degps,
// rate_limited_longest_s, max_abs_surface_deg, finite.
nlohmann::json runToJson(const RunMetrics& m) {
  nlohmann::json j;
  for (int i = 0; i < 3; ++i) {
    j["tracking_deg"][kChannel[i]]["pre12"] = {{"mean_abs", rad2deg(m.tracking_pre[i].mean_abs)},
                                               {"rms", rad2deg(m.tracking_pre[i].rms)}};
    j["tracking_deg"][kChannel[i]]["post12"] = {{"mean_abs", rad2deg(m.tracking_post[i].mean_abs)},
                                                {"rms", rad2deg(m.tracking_post[i].rms)}};
  }
  j["steps"] = nlohmann::json::array();
  for (const StepMetrics& s : m.steps)
    j["steps"].push_back({{"channel", kChannel[s.channel]},
                          {"t", s.t_s},
                          {"delta_deg", rad2deg(s.delta_rad)},
                          {"window_s", s.window_s},
                          {"rise_s", optionalJson(s.rise_s)},
                          {"settle2_s", optionalJson(s.settle2_s)},
                          {"overshoot_pct", s.overshoot_pct},
                          {"iae_deg_s", rad2deg(s.iae_rad_s)},
                          {"rate_limited_s", s.rate_limited_s},
                          {"settle2_before_next_step_s", optionalJson(s.settle2_before_next_step_s)},
                          {"overshoot_before_next_step_pct", s.overshoot_before_next_step_pct}});
  for (int i = 0; i < 5; ++i)
    j["estimation_rms_post12"][kState[i]] = {{"raw", rad2deg(m.estimation_rms_raw[i])},
                                             {"ekf", rad2deg(m.estimation_rms_ekf[i])}};
  for (int i = 0; i < 3; ++i) {
    j["surface_std_post12_deg"][kSurface[i]] = rad2deg(m.surface_std_post_rad[i]);
    j["servo_rate_rms_post12_degps"][kSurface[i]] = rad2deg(m.servo_rate_rms_post_radps[i]);
    j["rate_limited_longest_s"][kSurface[i]] = m.longest_rate_limited_s[i];
  }
  j["max_abs_surface_deg"] = rad2deg(m.max_abs_surface_rad);
  j["finite"] = m.finite;
  return j;
}

nlohmann::json reportJson(const ReportHeader& h, const RunSet& runs) {
  nlohmann::json j;
  j["scenario"] = h.scenario;
  j["seed"] = h.seed;
  j["uncertainty"] = h.uncertainty;
  j["duration_s"] = h.duration_s;
  j["wall_s"] = h.wall_s;
  j["runs"] = nlohmann::json::object();
  for (const auto& [name, m] : runs) j["runs"][name] = runToJson(m);
  return j;
}

void printTable(std::ostream& out, const ReportHeader& h, const RunSet& runs) {
  std::vector<std::pair<std::string, const RunMetrics*>> cols;
  for (const char* name : {"ekf_in", "ekf_out"})
    if (auto it = runs.find(name); it != runs.end())
      cols.emplace_back(std::string(name) == "ekf_in" ? "EKF in" : "EKF out", &it->second);

  char line[256];
  std::snprintf(line, sizeof line, "scenario %s | seed %llu | uncertainty F = %+.2f | %.1f s simulated",
                h.scenario.c_str(), static_cast<unsigned long long>(h.seed), h.uncertainty, h.duration_s);
  out << line;
  if (h.wall_s > 0.0) {  // not known for a recording
    std::snprintf(line, sizeof line, " | wall %.3f s", h.wall_s);
    out << line;
  }
  out << "\n\n";
  const auto row = [&](const std::string& label, auto&& cell) {
    std::snprintf(line, sizeof line, "%-52s", label.c_str());
    out << line;
    for (const auto& c : cols) {
      std::snprintf(line, sizeof line, " %14s", cell(*c.second).c_str());
      out << line;
    }
    out << "\n";
  };
  std::snprintf(line, sizeof line, "%-52s", "metric");
  out << line;
  for (const auto& c : cols) {
    std::snprintf(line, sizeof line, " %14s", c.first.c_str());
    out << line;
  }
  out << "\n";
  for (int i = 0; i < 3; ++i)
    row(std::string("tracking RMS t>=12 s, ") + kChannel[i] + " [deg]",
        [&](const RunMetrics& m) { return fmt("%.3f", rad2deg(m.tracking_post[i].rms)); });
  for (int i = 0; i < 3; ++i)
    row(std::string("tracking mean|e| t>=12 s, ") + kChannel[i] + " [deg]",
        [&](const RunMetrics& m) { return fmt("%.3f", rad2deg(m.tracking_post[i].mean_abs)); });
  for (int i = 0; i < 3; ++i)
    row(std::string("tracking RMS t<12 s, ") + kChannel[i] + " [deg]",
        [&](const RunMetrics& m) { return fmt("%.3f", rad2deg(m.tracking_pre[i].rms)); });
  const std::size_t n_steps = cols.empty() ? 0 : cols.front().second->steps.size();
  for (std::size_t s = 0; s < n_steps; ++s) {
    const StepMetrics& st = cols.front().second->steps[s];
    char name[64];
    std::snprintf(name, sizeof name, "step %s %+.0f deg at %.0f s: ", kChannel[st.channel], rad2deg(st.delta_rad), st.t_s);
    row(std::string(name) + "rise 10-90% [s]", [&](const RunMetrics& m) { return fmtOpt(m.steps[s].rise_s); });
    row(std::string(name) + "settle 2% [s]", [&](const RunMetrics& m) { return fmtOpt(m.steps[s].settle2_s); });
    row(std::string(name) + "overshoot [%]", [&](const RunMetrics& m) { return fmt("%.2f", m.steps[s].overshoot_pct); });
    row(std::string(name) + "IAE [deg s]", [&](const RunMetrics& m) { return fmt("%.3f", rad2deg(m.steps[s].iae_rad_s)); });
    row(std::string(name) + "at servo rate limit [s]",
        [&](const RunMetrics& m) { return fmt("%.3f", m.steps[s].rate_limited_s); });
    row(std::string(name) + "settle 2% before next step [s]",
        [&](const RunMetrics& m) { return fmtOpt(m.steps[s].settle2_before_next_step_s); });
    row(std::string(name) + "overshoot before next step [%]",
        [&](const RunMetrics& m) { return fmt("%.2f", m.steps[s].overshoot_before_next_step_pct); });
  }
  for (int i = 0; i < 5; ++i) {
    const bool rate = i >= 2;
    row(std::string("estimation RMS t>=12 s, ") + kState[i] + (rate ? " [deg/s]" : " [deg]") + " raw/EKF",
        [&](const RunMetrics& m) {
          return fmt("%.2f", rad2deg(m.estimation_rms_raw[i])) + "/" + fmt("%.2f", rad2deg(m.estimation_rms_ekf[i]));
        });
  }
  for (int i = 0; i < 3; ++i)
    row(std::string("surface std t>=12 s, ") + kSurface[i] + " [deg]",
        [&](const RunMetrics& m) { return fmt("%.3f", rad2deg(m.surface_std_post_rad[i])); });
  for (int i = 0; i < 3; ++i)
    row(std::string("servo rate RMS t>=12 s, ") + kSurface[i] + " [deg/s]",
        [&](const RunMetrics& m) { return fmt("%.2f", rad2deg(m.servo_rate_rms_post_radps[i])); });
  row("max |surface| [deg]", [&](const RunMetrics& m) { return fmt("%.2f", rad2deg(m.max_abs_surface_rad)); });
  row("longest run at servo rate limit [s]",
      [&](const RunMetrics& m) { return fmt("%.3f", m.longest_rate_limited_s.maxCoeff()); });
  row("all values finite", [&](const RunMetrics& m) { return std::string(m.finite ? "yes" : "NO"); });
  const auto in = runs.find("ekf_in"), outr = runs.find("ekf_out");
  if (in != runs.end() && outr != runs.end() && in->second.tracking_post[2].rms > 0.0) {
    std::snprintf(line, sizeof line, "\nbeta RMS t>=12 s, EKF out / EKF in: %.2fx (paper: EKF-out beta error several times larger)\n",
                  outr->second.tracking_post[2].rms / in->second.tracking_post[2].rms);
    out << line;
  }
}

}  // namespace fcs::sim
