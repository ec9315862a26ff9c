// The paper scenario flown through each sensor fault mode of the noise
// injector, in simulated time: what the EKF and the controller's failsafes do,
// how fast, and how far the attitude strays (issue "fault tolerance" item 3).
// Each test prints its row of the fault table (docs/fault-tolerance.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"

namespace fcs {
namespace {

using test::ClosedLoopHarness;
using test::paperConfig;

constexpr std::uint32_t kXF = 0x1f;  // alpha beta p q r

struct FaultFlight {
  double detect_s = -1;      ///< first reaction (rejection, outlier, prediction, mode change) after the start
  double recover_s = -1;     ///< after the end: back to nominal with the EKF updating, for good
  double worst_err_deg = 0;  ///< max |attitude - filtered reference| over [start, end + 2 s]
  double clean_err_deg = 0;  ///< the same without the fault
  int rejected = 0;
  int outliers = 0;
  int hold_trim_samples = 0, degraded_samples = 0;
  bool finite = true;
  double max_surface_deg = 0;
};

double attitudeError(const ClosedLoopSample& s) {
  const Vec3 x1(s.truth.x[rb::kPhi], s.truth.alpha_rad, s.truth.beta_rad);
  return rad2deg((x1 - s.control.y_c).cwiseAbs().maxCoeff());
}

FaultFlight fly(const SensorFault& f, ControllerFeed feed = ControllerFeed::kEkf) {
  ClosedLoopConfig c = paperConfig(feed);
  // Up to 2 s after the fault (the window) and 1 s more to see it over.
  const double window_end = std::min(f.end_s, 57.0) + 2.0;
  ClosedLoopHarness clean(c);
  clean.runSeconds(window_end + 1.0);
  c.noise.faults.fault[0] = f;
  c.noise.faults.used[0] = true;
  ClosedLoopHarness h(c);
  h.runSeconds(window_end + 1.0);
  FaultFlight r;
  std::uint64_t outliers_before = 0;
  double last_bad = -1;
  for (std::size_t k = 0; k < h.samples().size(); ++k) {
    const ClosedLoopSample& s = h.samples()[k];
    const double t = s.truth.t_s;
    r.finite = r.finite && s.truth.x.allFinite() && s.delta_applied.allFinite();
    r.max_surface_deg = std::max(r.max_surface_deg, rad2deg(s.delta_applied.cwiseAbs().maxCoeff()));
    if (t < f.start_s) {
      outliers_before = s.estimate.outliers;
      continue;
    }
    const bool reacting = s.rejected > 0 || s.estimate.outlier || !s.estimate.updated || s.mode != ControllerMode::kNominal;
    if (reacting && r.detect_s < 0) r.detect_s = t - f.start_s;
    if (reacting) last_bad = t;
    r.rejected += s.rejected;
    r.hold_trim_samples += s.mode == ControllerMode::kHoldTrim;
    r.degraded_samples += s.mode == ControllerMode::kDegradedRaw;
    if (t <= window_end) {
      r.worst_err_deg = std::max(r.worst_err_deg, attitudeError(s));
      r.clean_err_deg = std::max(r.clean_err_deg, attitudeError(clean.samples()[k]));
    }
  }
  r.outliers = static_cast<int>(h.samples().back().estimate.outliers - outliers_before);
  if (last_bad >= f.end_s) r.recover_s = last_bad + c.plant.Ts_s - f.end_s;
  else if (last_bad >= 0) r.recover_s = 0;
  std::printf("| %-7s | %s | detect %.3f s | recover %.3f s | worst error %.2f deg (no fault %.2f) | rejected %d | "
              "outliers %d | hold trim %d, degraded %d samples | max surface %.1f deg |\n",
              faultKindName(f.kind), feed == ControllerFeed::kEkf ? "EKF in " : "EKF out", r.detect_s, r.recover_s,
              r.worst_err_deg, r.clean_err_deg, r.rejected, r.outliers, r.hold_trim_samples, r.degraded_samples,
              r.max_surface_deg);
  return r;
}

SensorFault fault(FaultKind kind, std::uint32_t channels, double start_s, double end_s) {
  SensorFault f;
  f.kind = kind;
  f.channels = channels;
  f.start_s = start_s;
  f.end_s = end_s;
  return f;
}

void expectSafe(const FaultFlight& r) {
  EXPECT_TRUE(r.finite);
  EXPECT_LE(r.max_surface_deg, 25.0 + 1e-9);
}

TEST(SensorFaultFlight, ShortDropoutBurstsArePredictedThroughInNominalMode) {
  // GIVEN 3-sample dropouts of every estimator channel, starting with 5 % chance a sample, over 5 s of the roll step
  SensorFault f = fault(FaultKind::kDropout, kXF, 20.0, 25.0);
  f.probability = 0.05;
  f.burst_samples = 3;
  const FaultFlight r = fly(f);
  // THEN each lost sample is rejected (never reaches the EKF, which predicts), the controller stays nominal
  expectSafe(r);
  EXPECT_GT(r.rejected, 100);
  EXPECT_EQ(r.hold_trim_samples, 0);
  EXPECT_EQ(r.degraded_samples, 0);
  EXPECT_LT(r.worst_err_deg, r.clean_err_deg + 1.0);
  EXPECT_LT(r.recover_s, 0.02);
}

TEST(SensorFaultFlight, LongDropoutHoldsTrimThenReturnsToNominal) {
  // GIVEN every estimator channel lost for 0.5 s in cruise
  const FaultFlight r = fly(fault(FaultKind::kDropout, kXF, 30.0, 30.5));
  // THEN hold trim once the last good measurement is 50 ms old; nominal again 0.1 s after they return
  expectSafe(r);
  EXPECT_LE(r.detect_s, 0.0051);
  EXPECT_GT(r.hold_trim_samples, 80);
  EXPECT_LE(r.recover_s, 0.1 + 0.0051);
  EXPECT_LT(r.worst_err_deg, r.clean_err_deg + 2.5);  // the 0.5 s on trim costs at most 2.5 deg
}

TEST(SensorFaultFlight, RateSpikesAreGatedByTheEkf) {
  // GIVEN +-30 deg/s spikes on q and p, 2 % of the samples, for 20 s
  SensorFault f = fault(FaultKind::kSpike, (1u << ch::kP) | (1u << ch::kQ), 20.0, 40.0);
  f.probability = 0.02;
  f.magnitude = deg2rad(30);
  const FaultFlight r = fly(f);
  // THEN the NIS gate rejects them (about 80 spikes) and the attitude hardly notices
  expectSafe(r);
  EXPECT_GT(r.outliers, 50);
  EXPECT_EQ(r.hold_trim_samples, 0);
  EXPECT_LT(r.worst_err_deg, r.clean_err_deg + 0.5);
}

TEST(SensorFaultFlight, StuckPitchRateStaysBounded) {
  const FaultFlight r = fly(fault(FaultKind::kStuck, 1u << ch::kQ, 30.0, 33.0));
  expectSafe(r);
  EXPECT_LT(r.worst_err_deg, 10.0);
}

TEST(SensorFaultFlight, AlphaBiasStepShiftsTrackingButStaysBounded) {
  SensorFault f = fault(FaultKind::kBias, 1u << ch::kAlpha, 30.0, 35.0);
  f.magnitude = deg2rad(2);
  const FaultFlight r = fly(f);
  expectSafe(r);
  EXPECT_LT(r.worst_err_deg, 5.0);
}

TEST(SensorFaultFlight, ExtraDelayStaysBounded) {
  SensorFault f = fault(FaultKind::kDelay, kXF, 20.0, 25.0);
  f.delay_samples = 8;
  const FaultFlight r = fly(f);
  expectSafe(r);
  EXPECT_LT(r.worst_err_deg, 10.0);
}

TEST(SensorFaultFlight, WithTheEkfOutALongDropoutHoldsTrimToo) {
  const FaultFlight r = fly(fault(FaultKind::kDropout, kXF, 30.0, 30.5), ControllerFeed::kRaw);
  expectSafe(r);
  EXPECT_GT(r.hold_trim_samples, 80);
  EXPECT_EQ(r.degraded_samples, 0);  // nothing to degrade to: the raw measurements are the feed
  EXPECT_LT(r.worst_err_deg, r.clean_err_deg + 2.5);
}

}  // namespace
}  // namespace fcs
