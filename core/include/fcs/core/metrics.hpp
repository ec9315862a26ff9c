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
  ScenarioConfig scenario;
};

/// Metrics configuration matching a closed-loop configuration.
MetricsConfig metricsConfig(const ClosedLoopConfig& c);

struct ErrorStats {
  double mean_abs = 0.0, rms = 0.0;
};

struct StepMetrics {
  int channel = 0;
  double t_s = 0.0;
  double delta_rad = 0.0;
  std::optional<double> rise_s;      ///< 10-90 % of the step
  std::optional<double> settle2_s;   ///< last entry into the +/-2 % band before the next step
  double overshoot_pct = 0.0;
  double rate_limited_s = 0.0;       ///< longest run of any servo at its rate limit until settled
};

struct RunMetrics {
  ErrorStats tracking_pre[3], tracking_post[3];   ///< per x1 channel, rad
  std::vector<StepMetrics> steps;                 ///< in time order, those within the trace
  double estimation_rms_raw[5] = {}, estimation_rms_ekf[5] = {};  ///< after split, per x_F state
  Vec3 surface_std_post_rad = Vec3::Zero();
  double max_abs_surface_rad = 0.0;
  Vec3 longest_rate_limited_s = Vec3::Zero();     ///< longest run at the servo rate limit, per surface
  bool finite = true;
};

RunMetrics computeMetrics(const std::vector<MetricsSample>& trace, const MetricsConfig& config);

}  // namespace fcs
