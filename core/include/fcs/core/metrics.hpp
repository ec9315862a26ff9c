#pragma once
// Scenario metrics (spec: "Metrics"): tracking errors (true state - y_c) before
// and after the noise switch-on, step responses, estimation errors, surface
// activity. Computed from per-sample rows that both the in-process loop and a
// node-set recording can produce.
#include <optional>
#include <vector>

#include "fcs/core/closed_loop.hpp"

namespace fcs {

/// The signals metrics need at one sample.
struct MetricsSample {
  double t_s = 0.0;
  Vec3 x1_true = Vec3::Zero();   ///< [phi alpha beta]
  Vec3 y_r = Vec3::Zero();       ///< reference
  Vec3 y_c = Vec3::Zero();       ///< filtered reference
  Vec5 xF_true = Vec5::Zero();   ///< [alpha beta p q r]
  Vec5 xF_meas = Vec5::Zero();
  Vec5 xF_est = Vec5::Zero();
  Vec3 surface_rad = Vec3::Zero();
  Vec3 servo_rate_radps = Vec3::Zero();
  bool finite = true;            ///< every value of the underlying sample was finite
};

MetricsSample metricsSample(const ClosedLoopSample& s);

struct MetricsConfig {
  double Ts_s = 0.005;
  double split_s = 12.0;               ///< "pre12"/"post12" boundary: the noise switch-on
  double rate_limit_radps = deg2rad(120.0);
  double settle_band = 0.02;           ///< settling band as a fraction of the step
  double settle_window_s = 3.0;        ///< longest step-response window (see StepMetrics)
  ScenarioConfig scenario;
};

/// Metrics configuration matching a closed-loop configuration.
MetricsConfig metricsConfig(const ClosedLoopConfig& c);

struct ErrorStats {
  double mean_abs = 0.0, rms = 0.0;
};

/// Response of the true state to one reference step, judged over a fixed window:
/// from the step to the first of the next step on the same channel, the noise
/// switch-on (split_s, if after the step), the end of the run, and settle_window_s
/// after the step. Why a window: noise that arrives later (from 12 s in the paper
/// scenario) leaves the 2 % band (0.4 deg on a 20 deg step) long after the response
/// is over, and "the last entry into the band before the next step" then measures
/// the noise, not the response (issue 15: 28.7 s at the Monte Carlo p95). 3 s is five
/// times the roll step's settling target: a response still outside the band after it
/// has not settled. A step flown in noise is still judged with that noise in its window.
struct StepMetrics {
  int channel = 0;
  double t_s = 0.0;
  double delta_rad = 0.0;
  double window_s = 0.0;             ///< length of the window the figures below are taken over
  std::optional<double> rise_s;      ///< 10-90 % of the step, in the window
  /// Time after which |x - r| stays within the +/-2 % band for the rest of the window;
  /// empty when the last sample of the window is outside the band (never settled).
  std::optional<double> settle2_s;
  double overshoot_pct = 0.0;        ///< largest excursion past the new level in the window, % of the step
  double iae_rad_s = 0.0;            ///< integral of |x - r| over the window (r: the reference after the step)
  double rate_limited_s = 0.0;       ///< longest run of any servo at its rate limit until settled (or the window's end)
  /// The former settle2_s and overshoot_pct, kept so earlier figures stay comparable: taken
  /// until the next step on the channel (or the run's end), noise included; settling is the
  /// last entry into the band.
  std::optional<double> settle2_before_next_step_s;
  double overshoot_before_next_step_pct = 0.0;
};

struct RunMetrics {
  ErrorStats tracking_pre[3], tracking_post[3];   ///< per x1 channel, rad
  std::vector<StepMetrics> steps;                 ///< in time order, those within the trace
  double estimation_rms_raw[5] = {}, estimation_rms_ekf[5] = {};  ///< after split, per x_F state
  Vec3 surface_std_post_rad = Vec3::Zero();
  Vec3 servo_rate_rms_post_radps = Vec3::Zero();  ///< surface activity after split, per surface
  double max_abs_surface_rad = 0.0;
  Vec3 longest_rate_limited_s = Vec3::Zero();     ///< longest run at the servo rate limit, per surface
  bool finite = true;
};

RunMetrics computeMetrics(const std::vector<MetricsSample>& trace, const MetricsConfig& config);

}  // namespace fcs
