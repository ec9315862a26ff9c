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

// One pass over the samples of [from_s, to_s) against the band around the level
// after the step: crossings, peak, last sample outside the band, |error| integral.
struct BandScan {
  std::optional<double> t10, t90, t_last_out;
  double peak = 0.0;  ///< largest progress - 1 (0 at the new level)
  double iae = 0.0;
};

BandScan scan(const std::vector<MetricsSample>& trace, const MetricsConfig& cfg, const ReferenceStep& st, double from_s,
              double to_s) {
  const double half = 0.5 * cfg.Ts_s;
  const double magnitude = std::abs(st.delta_rad);
  const double sign = st.delta_rad >= 0 ? 1.0 : -1.0;
  const double band = cfg.settle_band * magnitude;
  BandScan b;
  std::optional<double> r_after;
  for (const MetricsSample& s : trace) {
    if (s.t_s < from_s - half) continue;
    if (s.t_s >= to_s - half) break;
    if (!r_after) r_after = s.y_r[st.channel];
    const double x = s.x1_true[st.channel];
    const double progress = 1.0 + sign * (x - *r_after) / magnitude;  // 0 at the old level, 1 at the new
    if (!b.t10 && progress >= 0.1) b.t10 = s.t_s;
    if (!b.t90 && progress >= 0.9) b.t90 = s.t_s;
    b.peak = std::max(b.peak, progress - 1.0);
    b.iae += std::abs(x - *r_after) * cfg.Ts_s;
    if (std::abs(x - *r_after) > band) b.t_last_out = s.t_s;
  }
  return b;
}

// Settled only if the response is inside the band before [t_step, t_end) ends: at
// least its last sample.
std::optional<double> settleTime(const BandScan& b, const MetricsConfig& cfg, double t_step, double t_end) {
  if (!b.t_last_out) return 0.0;
  if (*b.t_last_out < t_end - 1.5 * cfg.Ts_s) return *b.t_last_out + cfg.Ts_s - t_step;
  return std::nullopt;
}

// Response of the true state to one reference step, from the reference level
// before the step to the level after it (a steady offset counts as error).
StepMetrics stepResponse(const std::vector<MetricsSample>& trace, const MetricsConfig& cfg, int index) {
  const ReferenceStep& st = cfg.scenario.steps[static_cast<std::size_t>(index)];
  StepMetrics m;
  m.channel = st.channel;
  m.t_s = st.t_s;
  m.delta_rad = st.delta_rad;
  // Until the next step on the same channel, or the end of the run.
  double t_next = cfg.scenario.duration_s;
  for (int j = 0; j < cfg.scenario.n_steps; ++j) {
    const ReferenceStep& o = cfg.scenario.steps[static_cast<std::size_t>(j)];
    if (o.channel == st.channel && o.t_s > st.t_s) t_next = std::min(t_next, o.t_s);
  }
  // The window (StepMetrics): also ends at the noise switch-on and settle_window_s after the step.
  double t_window = std::min(t_next, st.t_s + cfg.settle_window_s);
  if (cfg.split_s > st.t_s) t_window = std::min(t_window, cfg.split_s);
  m.window_s = t_window - st.t_s;

  const BandScan w = scan(trace, cfg, st, st.t_s, t_window);
  if (w.t10 && w.t90) m.rise_s = *w.t90 - *w.t10;
  m.settle2_s = settleTime(w, cfg, st.t_s, t_window);
  m.overshoot_pct = 100.0 * w.peak;
  m.iae_rad_s = w.iae;
  const BandScan to_next = scan(trace, cfg, st, st.t_s, t_next);
  m.settle2_before_next_step_s = settleTime(to_next, cfg, st.t_s, t_next);
  m.overshoot_before_next_step_pct = 100.0 * to_next.peak;

  // Servo rate limiting during the transient: from the step until it settles.
  const double half = 0.5 * cfg.Ts_s;
  const double t_transient_end = m.settle2_s ? st.t_s + *m.settle2_s : t_window;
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
  Moments pre[3], post[3], raw[5], ekf[5], surf[3], surf_rate[3];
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
      for (int i = 0; i < 3; ++i) {
        surf[i].add(s.surface_rad[i]);
        surf_rate[i].add(s.servo_rate_radps[i]);
      }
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
    r.servo_rate_rms_post_radps[i] = surf_rate[i].rms();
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
