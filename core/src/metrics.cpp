#include "fcs/core/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace fcs {
namespace {

bool allFinite(const ClosedLoopSample& s) {
  return s.truth.x.allFinite() && s.truth.surface_rad.allFinite() && s.measured.y.allFinite() &&
         s.estimate.x_hat.allFinite() && s.estimate.P_diag.allFinite() && s.control.delta_cmd.allFinite() &&
         s.control.y_c.allFinite() && std::isfinite(s.truth.V_mps);
}

struct Moments {
  double sum = 0.0, sum_abs = 0.0, sum_sq = 0.0;
  int n = 0;
  void add(double e) {
    sum += e;
    sum_abs += std::abs(e);
    sum_sq += e * e;
    ++n;
  }
  ErrorStats stats() const { return n ? ErrorStats{sum_abs / n, std::sqrt(sum_sq / n)} : ErrorStats{}; }
  double rms() const { return n ? std::sqrt(sum_sq / n) : 0.0; }
  double stddev() const { return n ? std::sqrt(std::max(0.0, sum_sq / n - (sum / n) * (sum / n))) : 0.0; }
};

bool atRateLimit(const MetricsSample& s, const MetricsConfig& cfg, int surface) {
  return std::abs(s.servo_rate_radps[surface]) >= cfg.rate_limit_radps * (1.0 - 1e-9);
}

// Response of the true state to one reference step, from the reference level
// before the step to the level after it (a steady offset counts as error).
StepMetrics stepResponse(const std::vector<MetricsSample>& trace, const MetricsConfig& cfg, int index) {
  const ReferenceStep& st = cfg.scenario.steps[static_cast<std::size_t>(index)];
  StepMetrics m;
  m.channel = st.channel;
  m.t_s = st.t_s;
  m.delta_rad = st.delta_rad;
  // Window: until the next step on the same channel, or the end of the run.
  double t_end = cfg.scenario.duration_s;
  for (int j = 0; j < cfg.scenario.n_steps; ++j) {
    const ReferenceStep& o = cfg.scenario.steps[static_cast<std::size_t>(j)];
    if (o.channel == st.channel && o.t_s > st.t_s) t_end = std::min(t_end, o.t_s);
  }
  const double half = 0.5 * cfg.Ts_s;
  const double magnitude = std::abs(st.delta_rad);
  const double sign = st.delta_rad >= 0 ? 1.0 : -1.0;
  const double band = cfg.settle_band * magnitude;

  std::optional<double> r_after;
  std::optional<double> t10, t90, t_last_out;
  double peak = 0.0;
  for (const MetricsSample& s : trace) {
    if (s.t_s < st.t_s - half) continue;
    if (s.t_s >= t_end - half) break;
    if (!r_after) r_after = s.y_r[st.channel];
    const double x = s.x1_true[st.channel];
    const double progress = 1.0 + sign * (x - *r_after) / magnitude;  // 0 at the old level, 1 at the new
    if (!t10 && progress >= 0.1) t10 = s.t_s;
    if (!t90 && progress >= 0.9) t90 = s.t_s;
    peak = std::max(peak, progress - 1.0);
    if (std::abs(x - *r_after) > band) t_last_out = s.t_s;
  }
  if (t10 && t90) m.rise_s = *t90 - *t10;
  // Settled only if the response is inside the band before the window ends.
  if (!t_last_out) m.settle2_s = 0.0;
  else if (*t_last_out < t_end - 1.5 * cfg.Ts_s) m.settle2_s = *t_last_out + cfg.Ts_s - st.t_s;
  m.overshoot_pct = 100.0 * peak;

  // Servo rate limiting during the transient: from the step until it settles.
  const double t_transient_end = m.settle2_s ? st.t_s + *m.settle2_s : t_end;
  Vec3 limited_run = Vec3::Zero();
  for (const MetricsSample& s : trace) {
    if (s.t_s < st.t_s - half) continue;
    if (s.t_s >= t_transient_end - half) break;
    for (int i = 0; i < 3; ++i) {
      limited_run[i] = atRateLimit(s, cfg, i) ? limited_run[i] + cfg.Ts_s : 0.0;
      m.rate_limited_s = std::max(m.rate_limited_s, limited_run[i]);
    }
  }
  return m;
}

}  // namespace

MetricsSample metricsSample(const ClosedLoopSample& s) {
  MetricsSample m;
  m.t_s = s.truth.t_s;
  m.x1_true = Vec3(s.truth.x[rb::kPhi], s.truth.alpha_rad, s.truth.beta_rad);
  m.y_r = s.y_r;
  m.y_c = s.control.y_c;
  m.xF_true << s.truth.alpha_rad, s.truth.beta_rad, s.truth.x.segment<3>(rb::kP);
  m.xF_meas = s.measured.xF();
  m.xF_est = s.estimate.x_hat;
  m.surface_rad = s.truth.surface_rad;
  m.servo_rate_radps = s.truth.servo_rate_radps;
  m.finite = allFinite(s);
  return m;
}

MetricsConfig metricsConfig(const ClosedLoopConfig& c) {
  MetricsConfig m;
  m.Ts_s = c.plant.Ts_s;
  m.split_s = c.noise.switch_on_s;
  m.rate_limit_radps = c.plant.actuator.rate_limit_radps;
  m.scenario = c.scenario;
  return m;
}

RunMetrics computeMetrics(const std::vector<MetricsSample>& trace, const MetricsConfig& cfg) {
  RunMetrics r;
  Moments pre[3], post[3], raw[5], ekf[5], surf[3];
  Vec3 run_s = Vec3::Zero();
  for (const MetricsSample& s : trace) {
    r.finite = r.finite && s.finite;
    const bool after = s.t_s >= cfg.split_s - 0.5 * cfg.Ts_s;
    const Vec3 e = s.x1_true - s.y_c;
    for (int i = 0; i < 3; ++i) (after ? post[i] : pre[i]).add(e[i]);
    if (after) {
      for (int i = 0; i < 5; ++i) {
        raw[i].add(s.xF_meas[i] - s.xF_true[i]);
        ekf[i].add(s.xF_est[i] - s.xF_true[i]);
      }
      for (int i = 0; i < 3; ++i) surf[i].add(s.surface_rad[i]);
    }
    r.max_abs_surface_rad = std::max(r.max_abs_surface_rad, s.surface_rad.cwiseAbs().maxCoeff());
    for (int i = 0; i < 3; ++i) {
      run_s[i] = atRateLimit(s, cfg, i) ? run_s[i] + cfg.Ts_s : 0.0;
      r.longest_rate_limited_s[i] = std::max(r.longest_rate_limited_s[i], run_s[i]);
    }
  }
  for (int i = 0; i < 3; ++i) {
    r.tracking_pre[i] = pre[i].stats();
    r.tracking_post[i] = post[i].stats();
    r.surface_std_post_rad[i] = surf[i].stddev();
  }
  for (int i = 0; i < 5; ++i) {
    r.estimation_rms_raw[i] = raw[i].rms();
    r.estimation_rms_ekf[i] = ekf[i].rms();
  }
  std::vector<int> order(static_cast<std::size_t>(cfg.scenario.n_steps));
  for (int i = 0; i < cfg.scenario.n_steps; ++i) order[static_cast<std::size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return cfg.scenario.steps[static_cast<std::size_t>(a)].t_s < cfg.scenario.steps[static_cast<std::size_t>(b)].t_s;
  });
  // Steps after the last sample did not happen in this run (a shortened scenario).
  const double t_last = trace.empty() ? 0.0 : trace.back().t_s;
  for (int i : order)
    if (cfg.scenario.steps[static_cast<std::size_t>(i)].t_s <= t_last) r.steps.push_back(stepResponse(trace, cfg, i));
  return r;
}

}  // namespace fcs
