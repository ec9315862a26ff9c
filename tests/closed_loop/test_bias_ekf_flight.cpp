// Issue 15: the EKF with model-error and bias states (ekf.augment bias) in the
// paper scenario, against the 5-state filter it replaces as the default. The
// plant is 30 % off the filter's model, the vanes and gyros read +0.2 (deg,
// deg/s) from 12 s on, and phi_dot carries the spec's d1 disturbance.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "harness.hpp"

namespace fcs::test {
namespace {

class AugmentedEkfFlight : public ::testing::Test {
 protected:
  static ClosedLoopConfig with(EkfAugment augment) {
    ClosedLoopConfig c = paperConfig(ControllerFeed::kEkf);
    c.ekf.augment = augment;
    return c;
  }
  static void SetUpTestSuite() {
    augmented_ = std::make_unique<ClosedLoopHarness>(with(EkfAugment::kBias));
    augmented_->runToEnd();
    spec_ = std::make_unique<ClosedLoopHarness>(with(EkfAugment::kNone));
    spec_->runToEnd();
  }
  static void TearDownTestSuite() {
    augmented_.reset();
    spec_.reset();
  }
  /// Mean and largest |x_hat - truth| of alpha over [t0, t1) (rad).
  static std::pair<double, double> alphaEstimateError(const ClosedLoopHarness& h, double t0_s, double t1_s) {
    double sum = 0.0, worst = 0.0;
    int n = 0;
    for (const ClosedLoopSample& s : h.samples()) {
      if (s.truth.t_s < t0_s || s.truth.t_s >= t1_s) continue;
      const double e = std::abs(s.estimate.x_hat[xf::kAlpha] - s.truth.alpha_rad);
      sum += e;
      worst = std::max(worst, e);
      ++n;
    }
    return {sum / n, worst};
  }
  static inline std::unique_ptr<ClosedLoopHarness> augmented_, spec_;
};

TEST_F(AugmentedEkfFlight, AlphaEstimateNoLongerSettlesOffTheCleanMeasurementBeforeNoiseOn) {
  // GIVEN clean measurements before 12 s WHEN both filters fly from 1 s to 12 s
  const auto [aug_mean, aug_worst] = alphaEstimateError(*augmented_, 1.0, 12.0);
  const auto [spec_mean, spec_worst] = alphaEstimateError(*spec_, 1.0, 12.0);
  // THEN the 5-state filter sits about 0.2 deg off (its model is 30 % off the plant)
  // and the augmented one, whose model-error states absorb that, stays within 0.05 deg
  EXPECT_GE(rad2deg(spec_mean), 0.15);
  EXPECT_LE(rad2deg(aug_mean), 0.05);
  EXPECT_LE(rad2deg(aug_worst), 0.3);
  (void)spec_worst;
}

TEST_F(AugmentedEkfFlight, MeetsTheIssueTrackingTargetsAfterNoiseOn) {
  // GIVEN noise and +0.2 sensor biases from 12 s WHEN the augmented filter feeds the controller
  const RunMetrics m = augmented_->metrics();
  // THEN tracking RMS phi / alpha / beta is within 0.20 / 0.20 / 0.25 deg (5-state: 0.19 / 0.37 / 0.35)
  EXPECT_LE(rad2deg(m.tracking_post[att::kPhi].rms), 0.20);
  EXPECT_LE(rad2deg(m.tracking_post[att::kAlpha].rms), 0.20);
  EXPECT_LE(rad2deg(m.tracking_post[att::kBeta].rms), 0.25);
  const RunMetrics s = spec_->metrics();
  EXPECT_GT(rad2deg(s.tracking_post[att::kAlpha].rms), 0.30);  // (the 5-state filter does not)
}

TEST_F(AugmentedEkfFlight, CutsEveryMeasurementErrorToAQuarterOrLess) {
  // GIVEN the same run WHEN the estimate and the raw measurement are compared with the truth after 12 s
  const RunMetrics m = augmented_->metrics();
  // THEN the estimate's RMS error is at most a quarter of the measurement's for each of alpha beta p q r
  for (int i = 0; i < 5; ++i) EXPECT_LE(m.estimation_rms_ekf[i], 0.25 * m.estimation_rms_raw[i]) << "state " << i;
}

TEST_F(AugmentedEkfFlight, LearnsTheAlphaAndPitchYawGyroBiasesAndThePhiDisturbance) {
  // GIVEN the sensors' +0.2 deg (deg/s) bias from 12 s and d1 = 30 mrad/s on phi_dot
  // WHEN the estimates are averaged over [20 s, 60 s)
  Vec5 bias = Vec5::Zero();
  double d_phi = 0.0;
  int n = 0;
  for (const ClosedLoopSample& s : augmented_->samples()) {
    if (s.truth.t_s < 20.0) continue;
    bias += s.estimate.bias_hat;
    d_phi += s.estimate.phi_model_error_hat_radps;
    ++n;
  }
  bias /= n;
  d_phi /= n;
  // THEN b_alpha, b_q, b_r average within 0.1 of 0.2 (deg, deg/s); the p bias is no
  // state (docs/estimation.md): d_phi reads the disturbance less the p bias, to 3 mrad/s
  for (int i : {xf::kAlpha, xf::kQ, xf::kR}) EXPECT_NEAR(rad2deg(bias[i]), 0.2, 0.1) << "state " << i;
  EXPECT_EQ(bias[xf::kP], 0.0);
  EXPECT_NEAR(d_phi, 0.03 - deg2rad(0.2), 0.003);
}

}  // namespace
}  // namespace fcs::test
