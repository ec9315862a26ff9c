// Failsafes (failsafe.hpp): the controller's modes, the actuator-side hold and
// ramp, and the guarded EKF, on a clock the test owns.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fcs/core/closed_loop.hpp"
#include "fcs/core/failsafe.hpp"

namespace fcs {
namespace {

constexpr double kTs = 0.005;

/// A level measurement of the trimmed airframe.
SensorSample levelSample(std::int64_t k) {
  SensorSample s;
  s.step = k;
  s.t_s = static_cast<double>(k) * kTs;
  s.y[ch::kAlpha] = deg2rad(3);
  s.y[ch::kTheta] = deg2rad(3);
  s.y[ch::kV] = 22;
  s.y[ch::kH] = 100;
  s.y[ch::kServoE] = deg2rad(-4);
  s.thrust_N = 5;
  return s;
}

class SupervisorHarness {
 public:
  explicit SupervisorHarness(bool ekf_in = true)
      : config_(), supervisor_(config_.controller, config_.plant.airframe, ekf_in, Vec3(0.01, -0.07, 0.0),
                               config_.validation, config_.failsafe) {
    estimate_.valid = true;
    estimate_.x_hat[xf::kAlpha] = deg2rad(3);
  }
  /// One step at k with the inputs that "came" this step.
  const SupervisorOutput& step(bool measurement, bool estimate, bool reference = true) {
    SensorSample m = levelSample(k_);
    if (nan_measurement_) m.y[ch::kQ] = std::numeric_limits<double>::quiet_NaN();
    SupervisorInput in;
    in.now_s = static_cast<double>(k_) * kTs;
    if (measurement) in.measurement = &m;
    if (estimate) {
      in.estimate = &estimate_;
      in.estimate_t_s = in.now_s;
    }
    if (reference) {
      in.reference = &y_r_;
      in.reference_t_s = in.now_s;
    }
    ++k_;
    return supervisor_.step(in);
  }
  /// Steps for `seconds`; returns the mode at the end.
  ControllerMode runSeconds(double seconds, bool measurement, bool estimate, bool reference = true) {
    const auto n = static_cast<int>(seconds / kTs + 0.5);
    for (int i = 0; i < n; ++i) step(measurement, estimate, reference);
    return supervisor_.output().mode;
  }
  EkfOutput estimate_;
  Vec3 y_r_ = Vec3(0, deg2rad(3), 0);
  bool nan_measurement_ = false;  ///< the measurements that come carry a NaN rate

 private:
  ClosedLoopConfig config_;
  ControllerSupervisor supervisor_;
  std::int64_t k_ = 0;
};

TEST(ControllerSupervisor, FreshInputsFlyNominal) {
  SupervisorHarness h;
  EXPECT_EQ(h.runSeconds(0.5, true, true), ControllerMode::kNominal);
}

TEST(ControllerSupervisor, WithTheEkfOutMeasurementsAloneFlyNominal) {
  // GIVEN a supervisor configured with the EKF out, fed measurements and references but never an estimate
  SupervisorHarness h(/*ekf_in=*/false);
  // WHEN it runs
  const ControllerMode mode = h.runSeconds(0.5, true, false);
  // THEN it flies nominal on the raw measurements (no estimate is expected, so none is missing)
  EXPECT_EQ(mode, ControllerMode::kNominal);
  EXPECT_NE(h.step(true, false).control, nullptr);
}

TEST(ControllerSupervisor, StaleEstimateSwitchesToDegradedMode) {
  SupervisorHarness h;
  h.runSeconds(0.5, true, true);
  // GIVEN the EKF goes silent, WHEN 5 periods pass, THEN still nominal; after the 6th, degraded
  EXPECT_EQ(h.runSeconds(0.025, true, false), ControllerMode::kNominal);
  const SupervisorOutput& out = h.step(true, false);
  EXPECT_EQ(out.mode, ControllerMode::kDegradedRaw);
  EXPECT_TRUE(out.mode_changed);
  EXPECT_NE(out.control, nullptr);  // flying on raw measurements
}

TEST(ControllerSupervisor, InvalidEstimateIsDegradedEvenWhenFresh) {
  SupervisorHarness h;
  h.estimate_.valid = false;
  EXPECT_EQ(h.runSeconds(0.1, true, true), ControllerMode::kDegradedRaw);
}

TEST(ControllerSupervisor, StaleMeasurementsHoldTrimSurfaces) {
  SupervisorHarness h;
  h.runSeconds(0.5, true, true);
  h.runSeconds(0.1, false, false);
  const SupervisorOutput& out = h.step(false, false);
  EXPECT_EQ(out.mode, ControllerMode::kHoldTrim);
  EXPECT_EQ(out.delta_cmd, Vec3(0.01, -0.07, 0.0));
  EXPECT_EQ(out.control, nullptr);
}

TEST(ControllerSupervisor, ReturnsToNominalOnlyAfterRecoverTime) {
  SupervisorHarness h;
  h.runSeconds(0.5, true, true);
  EXPECT_EQ(h.runSeconds(0.2, false, false), ControllerMode::kHoldTrim);
  // WHEN both inputs come back, THEN the controller waits recover_s (0.1 s) before nominal
  EXPECT_EQ(h.runSeconds(0.09, true, true), ControllerMode::kHoldTrim);
  EXPECT_EQ(h.runSeconds(0.02, true, true), ControllerMode::kNominal);
}

TEST(ControllerSupervisor, EstimateAloneMissingRecoversThroughDegraded) {
  SupervisorHarness h;
  h.runSeconds(0.5, true, true);
  h.runSeconds(0.2, false, false);
  // measurements back, estimate not: hold -> degraded after recover_s
  EXPECT_EQ(h.runSeconds(0.11, true, false), ControllerMode::kDegradedRaw);
}

TEST(ControllerSupervisor, RejectedMeasurementsAgeLikeMissingOnes) {
  // GIVEN two controllers flying nominal, WHEN the EKF goes silent and then one gets only
  // NaN measurements while the other gets none, THEN every NaN one is rejected and
  // counted, and both go through the same modes at the same steps (degraded, hold trim).
  SupervisorHarness rejected, missing;
  rejected.runSeconds(0.5, true, true);
  missing.runSeconds(0.5, true, true);
  rejected.runSeconds(0.05, true, false);
  missing.runSeconds(0.05, true, false);
  ASSERT_EQ(rejected.step(true, false).mode, ControllerMode::kDegradedRaw);
  ASSERT_EQ(missing.step(true, false).mode, ControllerMode::kDegradedRaw);
  rejected.nan_measurement_ = true;
  bool held = false;
  for (int i = 0; i < 40; ++i) {
    const SupervisorOutput& a = rejected.step(true, false);
    EXPECT_EQ(a.rejected, 1) << "step " << i;
    EXPECT_EQ(a.last_rejection.why, Rejection::kNotFinite);
    EXPECT_EQ(a.last_rejected_input, 0);
    const SupervisorOutput& b = missing.step(false, false);
    EXPECT_EQ(a.mode, b.mode) << "step " << i;
    EXPECT_EQ(a.delta_cmd, b.delta_cmd) << "step " << i;
    held = held || a.mode == ControllerMode::kHoldTrim;
  }
  EXPECT_TRUE(held) << "0.2 s of rejected measurements never reached hold trim";
}

TEST(ControllerSupervisor, ARejectedFirstMeasurementIsCountedAndHoldsTrim) {
  SupervisorHarness h;
  h.nan_measurement_ = true;
  // GIVEN no good measurement yet WHEN a NaN one comes THEN it is rejected, counted, and trim is held
  const SupervisorOutput& out = h.step(true, true);
  EXPECT_EQ(out.rejected, 1);
  EXPECT_EQ(out.last_rejection.why, Rejection::kNotFinite);
  EXPECT_EQ(out.last_rejected_input, 0);
  EXPECT_EQ(out.mode, ControllerMode::kHoldTrim);
  EXPECT_EQ(out.delta_cmd, Vec3(0.01, -0.07, 0.0));
}

TEST(ControllerSupervisor, StaleReferenceIsHeldAndReported) {
  SupervisorHarness h;
  h.runSeconds(0.5, true, true);
  h.runSeconds(0.1, true, true, false);
  const SupervisorOutput& out = h.step(true, true, false);
  EXPECT_TRUE(out.reference_stale);
  EXPECT_EQ(out.mode, ControllerMode::kNominal);  // the last reference is flown
}

TEST(ControllerSupervisor, AnEstimateWithAnIsolatedChannelFliesItInDegradedSensorMode) {
  SupervisorHarness h;
  ASSERT_EQ(h.runSeconds(0.5, true, true), ControllerMode::kNominal);
  // GIVEN the EKF isolates q (stuck)
  h.estimate_.isolated = 1u << xf::kQ;
  h.estimate_.isolation_cause[xf::kQ] = FdiTest::kStuck;
  const SupervisorOutput& out = h.step(true, true);
  // THEN the mode says so at once, names the channel and its cause, and the estimate stays the feed
  EXPECT_EQ(out.mode, ControllerMode::kDegradedSensor);
  EXPECT_TRUE(out.mode_changed);
  EXPECT_EQ(out.isolated, 1u << xf::kQ);
  EXPECT_EQ(out.isolation_cause[xf::kQ], FdiTest::kStuck);
  EXPECT_NE(out.control, nullptr);
  char text[64];
  EXPECT_STREQ(isolationText(isolationCode(out.isolated, out.isolation_cause), text, sizeof text), "q stuck");
  // WHEN the channel returns THEN nominal at once (the FDI's recover_s was the wait)
  h.estimate_.isolated = 0;
  h.estimate_.isolation_cause[xf::kQ] = FdiTest::kNone;
  EXPECT_EQ(h.step(true, true).mode, ControllerMode::kNominal);
  // and a stale estimate still degrades to raw measurements, isolated channel or not
  h.estimate_.isolated = 1u << xf::kAlpha;
  EXPECT_EQ(h.runSeconds(0.05, true, false), ControllerMode::kDegradedRaw);
}

TEST(SurfaceFailsafe, HoldsTheLastCommandThenRampsToTrimAtTheRate) {
  const FailsafeConfig f;
  const Vec3 trim(0.0, -0.07, 0.0);
  SurfaceFailsafe s(kTs, trim, ValidationConfig{}, f);
  const Vec3 cmd(0.2, -0.2, 0.1);
  double t = 0;
  EXPECT_EQ(s.step(t, &cmd).state, SurfaceState::kCommanded);
  EXPECT_EQ(s.output().delta_cmd, cmd);
  // GIVEN no more commands: commanded for command_max_age_s, then held for hold_s
  for (t = kTs; t <= f.command_max_age_s + 1e-9; t += kTs) EXPECT_EQ(s.step(t, nullptr).state, SurfaceState::kCommanded);
  EXPECT_EQ(s.step(t, nullptr).state, SurfaceState::kHolding);
  for (t += kTs; t <= f.command_max_age_s + f.hold_s + 1e-9; t += kTs) EXPECT_EQ(s.step(t, nullptr).delta_cmd, cmd);
  // THEN every surface moves to trim at no more than ramp_rate
  Vec3 prev = s.output().delta_cmd;
  int steps = 0;
  for (; steps < 400 && s.output().delta_cmd != trim; ++steps, t += kTs) {
    const Vec3 u = s.step(t, nullptr).delta_cmd;
    EXPECT_EQ(s.output().state, SurfaceState::kRampingToTrim);
    EXPECT_LE((u - prev).cwiseAbs().maxCoeff(), f.ramp_rate_radps * kTs + 1e-15);
    prev = u;
  }
  EXPECT_EQ(s.output().delta_cmd, trim);
  // 0.2 rad at 20 deg/s: 0.573 s
  EXPECT_NEAR(steps * kTs, 0.2 / f.ramp_rate_radps, 2 * kTs);
  // a new command takes over at once
  EXPECT_EQ(s.step(t, &cmd).state, SurfaceState::kCommanded);
}

TEST(SurfaceFailsafe, RejectsOutOfLimitAndNaNCommands) {
  SurfaceFailsafe s(kTs, Vec3::Zero(), ValidationConfig{}, FailsafeConfig{});
  const Vec3 good(0.1, 0.1, 0.1), wild(0.1, 0.5, 0.1), nan(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  s.step(0.0, &good);
  EXPECT_EQ(s.step(kTs, &wild).rejection.why, Rejection::kOutOfRange);
  EXPECT_EQ(s.output().delta_cmd, good);
  EXPECT_EQ(s.step(2 * kTs, &nan).rejection.why, Rejection::kNotFinite);
  EXPECT_EQ(s.output().delta_cmd, good);
}

TEST(GuardedEkf, RejectedMeasurementNeverReachesTheFilter) {
  ClosedLoopConfig c;
  GuardedEkf ekf(c.ekf, c.plant.airframe, c.validation);
  SensorSample s = levelSample(0);
  ekf.step(&s);
  s = levelSample(1);
  s.y[ch::kAlpha] = deg2rad(45);  // beyond 30 deg
  const EkfOutput& e = ekf.step(&s);
  EXPECT_EQ(ekf.lastVerdict().why, Rejection::kOutOfRange);
  EXPECT_EQ(ekf.lastVerdict().field, ch::kAlpha);
  EXPECT_FALSE(e.updated);
  EXPECT_LT(e.x_hat[xf::kAlpha], deg2rad(10));
}

TEST(GuardedEkf, AFilterThatMissedOneAndAHalfSecondsOfFlightPicksItUpAgainWithoutIsolatingAChannel) {
  // GIVEN the paper flight's measurements (noise on, after 12 s), WHEN 1.5 s of them never reach the EKF
  // (its process was stopped and continued: realtime, fcs_launch's SixthNode test), THEN the jump is the
  // filter losing track, not five faulty sensors: the gate rejects it, the filter restarts on the
  // measurements, the FDI isolates nothing, and the estimate stays finite and follows the flight.
  ClosedLoopConfig c;
  ClosedLoop loop(c);
  GuardedEkf ekf(c.ekf, c.plant.airframe, c.validation, c.failsafe.fdi);
  const std::int64_t pause_from = 3000, pause_to = 3300, end = 4000;  // 15 s to 16.5 s, then to 20 s
  for (std::int64_t k = 0; k < end; ++k) {
    const ClosedLoopSample& s = loop.step();
    if (k >= pause_from && k < pause_to) continue;
    const EkfOutput& e = ekf.step(&s.measured);
    ASSERT_TRUE(e.x_hat.allFinite()) << "step " << k;
    EXPECT_EQ(e.isolated, 0) << "step " << k;
    if (k == end - 1) {
      EXPECT_TRUE(e.valid);
      EXPECT_LT(std::abs(e.x_hat[xf::kAlpha] - s.truth.alpha_rad), deg2rad(2));
    }
  }
}

}  // namespace
}  // namespace fcs
