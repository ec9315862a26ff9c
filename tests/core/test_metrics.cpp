// Step-response metrics (fcs/core/metrics.hpp, StepMetrics) on synthetic signals
// whose rise, settling, overshoot and error integral are known in closed form.
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "fcs/core/metrics.hpp"

namespace fcs {
namespace {

constexpr double kTs = 0.005;
constexpr double kStepT = 1.0;

/// A roll step of `delta_deg` at 1 s in a `duration_s` run whose noise switches on at `split_s`.
MetricsConfig rollStepConfig(double delta_deg, double split_s, double duration_s = 10.0) {
  MetricsConfig c;
  c.Ts_s = kTs;
  c.split_s = split_s;
  c.scenario = stepScenario(att::kPhi, kStepT, deg2rad(delta_deg), duration_s);
  return c;
}

/// The trace of phi(t) [deg] against the step of `c`; servo rates from `rate_radps` (zero if empty).
std::vector<MetricsSample> trace(const MetricsConfig& c, const std::function<double(double)>& phi_deg,
                                 const std::function<double(double)>& rate_radps = {}) {
  std::vector<MetricsSample> rows;
  const int n = static_cast<int>(c.scenario.duration_s / kTs + 0.5);
  const double delta = c.scenario.steps[0].delta_rad;
  for (int k = 0; k < n; ++k) {
    MetricsSample s;
    s.t_s = k * kTs;
    s.y_r[att::kPhi] = s.t_s >= kStepT - 0.5 * kTs ? delta : 0.0;
    s.y_c = s.y_r;
    s.x1_true[att::kPhi] = deg2rad(phi_deg(s.t_s));
    if (rate_radps) s.servo_rate_radps[0] = rate_radps(s.t_s);
    rows.push_back(s);
  }
  return rows;
}

/// 0 until the step, then a straight line to `to_deg` in 0.5 s, then held.
double ramp(double t, double to_deg) {
  if (t < kStepT) return 0.0;
  return t < kStepT + 0.5 ? to_deg * (t - kStepT) / 0.5 : to_deg;
}

StepMetrics onlyStep(const std::vector<MetricsSample>& rows, const MetricsConfig& c) {
  const RunMetrics m = computeMetrics(rows, c);
  EXPECT_EQ(m.steps.size(), 1u);
  return m.steps.at(0);
}

TEST(StepMetrics, RampIntoTheBandSettlesWhenItEntersAndRisesInFourTenths) {
  // GIVEN a 20 deg step followed by a 0.5 s ramp, no noise in the run
  const MetricsConfig c = rollStepConfig(20.0, 100.0);
  const StepMetrics s = onlyStep(trace(c, [](double t) { return ramp(t, 20.0); }), c);
  // THEN the window is the 3 s cap; 10-90 % takes 0.4 s; it enters the 2 % band at 98 % of the ramp
  EXPECT_DOUBLE_EQ(s.window_s, 3.0);
  ASSERT_TRUE(s.rise_s);
  EXPECT_NEAR(*s.rise_s, 0.4, kTs + 1e-9);
  ASSERT_TRUE(s.settle2_s);
  EXPECT_NEAR(*s.settle2_s, 0.49, kTs + 1e-9);
  EXPECT_NEAR(s.overshoot_pct, 0.0, 1e-9);
  // and with nothing after the window both definitions agree
  ASSERT_TRUE(s.settle2_before_next_step_s);
  EXPECT_DOUBLE_EQ(*s.settle2_before_next_step_s, *s.settle2_s);
}

TEST(StepMetrics, IntegratedAbsoluteErrorIsTheAreaBetweenRampAndStep) {
  // GIVEN the 0.5 s ramp to 20 deg: the error is a triangle of 20 deg x 0.5 s / 2 = 5 deg s
  const MetricsConfig c = rollStepConfig(20.0, 100.0);
  const StepMetrics s = onlyStep(trace(c, [](double t) { return ramp(t, 20.0); }), c);
  // THEN within one sample's rectangle (20 deg x Ts)
  EXPECT_NEAR(rad2deg(s.iae_rad_s), 5.0, 20.0 * kTs + 1e-9);
}

TEST(StepMetrics, LateNoiseAfterTheWindowDoesNotFoolTheWindowedSettling) {
  // GIVEN the settled ramp, then noise from 6 s: 1 deg spikes at 7 s and 8 s (outside the 0.4 deg band)
  const MetricsConfig c = rollStepConfig(20.0, 6.0);
  const auto noisy = [](double t) {
    const bool spike = std::abs(t - 7.0) < 0.5 * kTs || std::abs(t - 8.0) < 0.5 * kTs;
    return ramp(t, 20.0) + (spike ? 1.0 : 0.0);
  };
  const StepMetrics s = onlyStep(trace(c, noisy), c);
  const StepMetrics clean = onlyStep(trace(c, [](double t) { return ramp(t, 20.0); }), c);
  // THEN the windowed figures are those of the clean response
  ASSERT_TRUE(s.settle2_s);
  EXPECT_DOUBLE_EQ(*s.settle2_s, *clean.settle2_s);
  EXPECT_DOUBLE_EQ(s.overshoot_pct, clean.overshoot_pct);
  EXPECT_DOUBLE_EQ(s.iae_rad_s, clean.iae_rad_s);
  // and the former definition reports the last spike: 8 s + one sample - the step's 1 s
  ASSERT_TRUE(s.settle2_before_next_step_s);
  EXPECT_NEAR(*s.settle2_before_next_step_s, 7.005, 1e-9);
  EXPECT_NEAR(s.overshoot_before_next_step_pct, 5.0, 1e-6);  // the 1 deg spike over 20 deg
}

TEST(StepMetrics, WindowEndsAtTheNoiseSwitchOnWhenThatComesFirst) {
  // GIVEN noise switching on 1.5 s after the step, the ramp settled by then
  const MetricsConfig c = rollStepConfig(20.0, kStepT + 1.5);
  const StepMetrics s = onlyStep(trace(c, [](double t) { return ramp(t, 20.0); }), c);
  // THEN the window is 1.5 s and the response settled within it
  EXPECT_DOUBLE_EQ(s.window_s, 1.5);
  ASSERT_TRUE(s.settle2_s);
  EXPECT_NEAR(*s.settle2_s, 0.49, kTs + 1e-9);
}

TEST(StepMetrics, SteadyOffsetOutsideTheBandNeverSettles) {
  // GIVEN a response that stops 1 deg short of a 20 deg step (band 0.4 deg)
  const MetricsConfig c = rollStepConfig(20.0, 100.0);
  const StepMetrics s = onlyStep(trace(c, [](double t) { return ramp(t, 19.0); }), c);
  // THEN neither definition settles; rise is still measured (90 % = 18 deg is reached)
  EXPECT_FALSE(s.settle2_s);
  EXPECT_FALSE(s.settle2_before_next_step_s);
  EXPECT_TRUE(s.rise_s);
}

TEST(StepMetrics, ResponseThatEntersTheBandOnlyAfterTheWindowNeverSettles) {
  // GIVEN a 5 s ramp: inside the band only 4.9 s after the step, beyond the 3 s window
  const MetricsConfig c = rollStepConfig(20.0, 100.0);
  const auto slow = [](double t) { return t < kStepT ? 0.0 : 20.0 * std::min(1.0, (t - kStepT) / 5.0); };
  const StepMetrics s = onlyStep(trace(c, slow), c);
  // THEN the windowed settling is empty; the former definition, with 9 s to go, finds 4.9 s
  EXPECT_FALSE(s.settle2_s);
  ASSERT_TRUE(s.settle2_before_next_step_s);
  EXPECT_NEAR(*s.settle2_before_next_step_s, 4.9, kTs + 1e-9);
  // and rise needs 90 % = 4.5 s, past the window: not measured
  EXPECT_FALSE(s.rise_s);
}

TEST(StepMetrics, OvershootIsThePeakPastTheNewLevelInEitherDirection) {
  // GIVEN a ramp to 110 % of the step by 1.5 s, then back to 100 % by 2.0 s, for a +20 and a -20 deg step
  for (double delta : {20.0, -20.0}) {
    SCOPED_TRACE(delta);
    const MetricsConfig c = rollStepConfig(delta, 100.0);
    const auto overshooting = [delta](double t) {
      if (t < kStepT + 0.5) return ramp(t, 1.1 * delta);
      return t < kStepT + 1.0 ? delta * (1.1 - 0.1 * (t - kStepT - 0.5) / 0.5) : delta;
    };
    const StepMetrics s = onlyStep(trace(c, overshooting), c);
    // THEN overshoot 10 %; back inside the band (below 102 %) 0.4 s after the peak
    EXPECT_NEAR(s.overshoot_pct, 10.0, 1e-6);
    ASSERT_TRUE(s.settle2_s);
    EXPECT_NEAR(*s.settle2_s, 0.9, kTs + 1e-9);
  }
}

TEST(StepMetrics, RateLimitIsCountedUntilSettledOnly) {
  // GIVEN the aileron at its rate limit for 0.1 s from the step, and again for 0.2 s at 3.5 s (settled)
  const MetricsConfig c = rollStepConfig(20.0, 100.0);
  const auto rate = [&](double t) {
    const bool during = (t >= kStepT - 1e-9 && t < kStepT + 0.1 - 1e-9) || (t >= 3.5 - 1e-9 && t < 3.7 - 1e-9);
    return during ? -c.rate_limit_radps : 0.0;
  };
  const StepMetrics s = onlyStep(trace(c, [](double t) { return ramp(t, 20.0); }, rate), c);
  // THEN the step's figure is the run before it settled
  EXPECT_NEAR(s.rate_limited_s, 0.1, 1e-9);
}

}  // namespace
}  // namespace fcs
