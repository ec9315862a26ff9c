// The paper scenario (spec: "The paper scenario") against the targets of the
// core issue: tracking, roll step, EKF benefit, estimation quality, limits.
#include <gtest/gtest.h>

#include <memory>

#include "harness.hpp"

namespace fcs::test {
namespace {

class PaperScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ekf_in_ = std::make_unique<ClosedLoopHarness>(paperConfig(ControllerFeed::kEkf));
    ekf_in_->runToEnd();
    in_ = ekf_in_->metrics();
    ekf_out_ = std::make_unique<ClosedLoopHarness>(paperConfig(ControllerFeed::kRaw));
    ekf_out_->runToEnd();
    out_ = ekf_out_->metrics();
  }
  static void TearDownTestSuite() {
    ekf_in_.reset();
    ekf_out_.reset();
  }
  static const StepMetrics& firstRollStep() {
    for (const StepMetrics& s : in_.steps)
      if (s.channel == att::kPhi) return s;
    throw std::logic_error("paper scenario has no roll step");
  }

  static inline std::unique_ptr<ClosedLoopHarness> ekf_in_, ekf_out_;
  static inline RunMetrics in_, out_;
};

TEST_F(PaperScenario, RunsTheWholeSixtySeconds) {
  EXPECT_EQ(ekf_in_->samples().size(), 12000u);
  EXPECT_EQ(ekf_out_->samples().size(), 12000u);
}

TEST_F(PaperScenario, EkfInTracksAttitudeWithinTargetsAfterNoiseOn) {
  // THEN RMS tracking error (true state - y_c) for t >= 12 s is within the targets.
  EXPECT_LE(rad2deg(in_.tracking_post[att::kPhi].rms), 0.5);
  EXPECT_LE(rad2deg(in_.tracking_post[att::kAlpha].rms), 0.6);
  EXPECT_LE(rad2deg(in_.tracking_post[att::kBeta].rms), 0.6);
}

TEST_F(PaperScenario, RollStepSettlesWithinOneSecondWithLittleOvershoot) {
  const StepMetrics& roll = firstRollStep();
  ASSERT_DOUBLE_EQ(roll.t_s, 5.0);
  ASSERT_TRUE(roll.settle2_s.has_value()) << "20 deg roll step never settled";
  EXPECT_LE(*roll.settle2_s, 1.0);
  EXPECT_LE(roll.overshoot_pct, 5.0);
  ASSERT_TRUE(roll.rise_s.has_value());
  EXPECT_GT(*roll.rise_s, 0.0);
}

TEST_F(PaperScenario, RollStepRidesNoServoRateLimitForMoreThanFiftyMilliseconds) {
  EXPECT_LE(firstRollStep().rate_limited_s, 0.050 + 1e-9);
}

TEST_F(PaperScenario, RemovingTheEkfInflatesSideslipErrorFiveFold) {
  // The paper's finding: without the EKF in the loop beta tracking is far worse.
  EXPECT_GE(out_.tracking_post[att::kBeta].rms, 5.0 * in_.tracking_post[att::kBeta].rms);
}

TEST_F(PaperScenario, EkfCutsEveryMeasurementErrorToAThirdOrLess) {
  for (int i = 0; i < 5; ++i) {
    SCOPED_TRACE(i);
    EXPECT_GT(in_.estimation_rms_raw[i], 0.0);
    EXPECT_LE(in_.estimation_rms_ekf[i], 0.35 * in_.estimation_rms_raw[i]);
  }
}

TEST_F(PaperScenario, EveryValueIsFiniteAndEverySurfaceWithinLimits) {
  for (const RunMetrics* m : {&in_, &out_}) {
    EXPECT_TRUE(m->finite);
    EXPECT_LE(m->max_abs_surface_rad, deg2rad(25.0) + 1e-12);
  }
}

}  // namespace
}  // namespace fcs::test
