// Second-order command filter with magnitude and rate limits (Farrell).
#include <gtest/gtest.h>

#include <cmath>

#include "fcs/core/command_filter.hpp"
#include "fcs/core/dtibs_controller.hpp"

namespace fcs {
namespace {

constexpr double kTs = 0.005;

TEST(CommandFilter, ConvergesToConstantInput) {
  // GIVEN filter 1's settings (wn 8, zeta 1) with its limits, starting at rest at 0
  const CommandFilterConfig cfg{8.0, 1.0, Vec3(deg2rad(60), deg2rad(15), deg2rad(10)),
                                Vec3(deg2rad(60), deg2rad(30), deg2rad(30))};
  CommandFilter f(cfg, kTs);
  f.reset(Vec3::Zero());
  const Vec3 u(deg2rad(20.0), deg2rad(-4.0), deg2rad(3.0));
  // WHEN a constant input inside the limits is held for 5 s
  for (int k = 0; k < 1000; ++k) f.step(u);
  // THEN value -> input and rate -> 0
  EXPECT_LT((f.value() - u).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(f.rate().cwiseAbs().maxCoeff(), 1e-8);
}

TEST(CommandFilter, ConvergesToMagnitudeLimitForOutOfRangeInput) {
  CommandFilterConfig cfg;
  cfg.magnitude_limit = Vec3(0.2, 0.3, 0.4);
  CommandFilter f(cfg, kTs);
  f.reset(Vec3::Zero());
  for (int k = 0; k < 1000; ++k) f.step(Vec3(5.0, -5.0, 0.1));
  EXPECT_LT((f.value() - Vec3(0.2, -0.3, 0.1)).cwiseAbs().maxCoeff(), 1e-9);
}

// Drives a filter with large steps back and forth and a large sine for 20 s; returns the largest
// |value|, |rate|, |value change| / Ts and |rate change| / Ts seen, per channel.
struct FilterExtremes {
  Vec3 value = Vec3::Zero(), rate = Vec3::Zero(), fd_rate = Vec3::Zero(), fd_accel = Vec3::Zero();
};

FilterExtremes driveHard(const CommandFilterConfig& cfg) {
  CommandFilter f(cfg, kTs);
  f.reset(Vec3::Zero());
  FilterExtremes e;
  Vec3 prev = f.value(), prev_rate = f.rate();
  for (int k = 0; k < 4000; ++k) {
    const double t = k * kTs;
    Vec3 u;
    const double square = std::fmod(t, 4.0) < 2.0 ? 1.0 : -1.0;
    u << 3.0 * square, 2.0 * std::sin(2.0 * kPi * 0.3 * t), -1.0 * square + 0.5 * std::sin(2.0 * kPi * 3.0 * t);
    f.step(u);
    e.value = e.value.cwiseMax(f.value().cwiseAbs());
    e.rate = e.rate.cwiseMax(f.rate().cwiseAbs());
    e.fd_rate = e.fd_rate.cwiseMax((f.value() - prev).cwiseAbs() / kTs);
    e.fd_accel = e.fd_accel.cwiseMax((f.rate() - prev_rate).cwiseAbs() / kTs);
    prev = f.value();
    prev_rate = f.rate();
  }
  return e;
}

void expectLimitsRespectedAndReached(const CommandFilterConfig& cfg) {
  const FilterExtremes e = driveHard(cfg);
  const Vec3& mag = cfg.magnitude_limit;
  const Vec3& rate = cfg.rate_limit;
  // THEN the output never exceeded the magnitude limit and its rate (reported, and actual over each
  // sample) never exceeded the rate limit by more than a numeric margin
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(e.value[i], mag[i] + 1e-12) << "channel " << i;
    EXPECT_LE(e.rate[i], rate[i] * (1.0 + 1e-9)) << "channel " << i;
    EXPECT_LE(e.fd_rate[i], rate[i] * (1.0 + 1e-9)) << "channel " << i;
  }
  // and both limits were actually reached (the test is not vacuous)
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(e.value[i], 0.99 * mag[i]) << "channel " << i;
    EXPECT_GT(e.rate[i], 0.99 * rate[i]) << "channel " << i;
    EXPECT_GT(e.fd_rate[i], 0.95 * rate[i]) << "channel " << i;
  }
}

TEST(CommandFilter, RespectsMagnitudeAndRateLimits) {
  // GIVEN Farrell's filter with filter 1's spec limits: |.| <= (60, 15, 10) deg, rate <= (60, 30, 30) deg/s
  const Vec3 mag(deg2rad(60), deg2rad(15), deg2rad(10)), rate(deg2rad(60), deg2rad(30), deg2rad(30));
  CommandFilterConfig cfg;
  cfg.wn_radps = 8.0;
  cfg.zeta = 1.0;
  cfg.magnitude_limit = mag;
  cfg.rate_limit = rate;
  // WHEN driven by large steps back and forth and a large sine (THEN: see the helper)
  expectLimitsRespectedAndReached(cfg);
}

TEST(CommandFilter, ShippedFilterOneRespectsItsLimitsIncludingAcceleration) {
  // GIVEN the controller's shipped filter 1 (which may add an acceleration limit to Farrell's form)
  const CommandFilterConfig cfg = DtibsConfig{}.filter1;
  expectLimitsRespectedAndReached(cfg);
  // and the rate never changes faster than the acceleration limit
  const FilterExtremes e = driveHard(cfg);
  for (int i = 0; i < 3; ++i) EXPECT_LE(e.fd_accel[i], cfg.accel_limit[i] * (1.0 + 1e-9)) << "channel " << i;
}

// Unit step response of x'' + 2 zeta wn x' + wn^2 x = wn^2 u from rest.
void stepResponse(double wn, double zeta, double t, double& x, double& xdot) {
  if (zeta == 1.0) {
    x = 1.0 - (1.0 + wn * t) * std::exp(-wn * t);
    xdot = wn * wn * t * std::exp(-wn * t);
  } else {
    const double wd = wn * std::sqrt(1.0 - zeta * zeta), s = zeta * wn;
    x = 1.0 - std::exp(-s * t) * (std::cos(wd * t) + s / wd * std::sin(wd * t));
    xdot = std::exp(-s * t) * (wn * wn / wd) * std::sin(wd * t);
  }
}

TEST(CommandFilter, UnlimitedFilterIsCriticallyDampedSecondOrderSystem) {
  // GIVEN an unlimited filter with wn = 8, zeta = 1 at rest at 0
  CommandFilter f(CommandFilterConfig{8.0, 1.0, Vec3::Constant(1e9), Vec3::Constant(1e9)}, kTs);
  f.reset(Vec3::Zero());
  const Vec3 u(1.0, -0.5, 2.0);
  // WHEN a step is applied
  for (int k = 0; k < 40; ++k) f.step(u);  // t = 0.2 s
  // THEN value and rate at t = 0.2 s are the analytic critically damped response, to 1e-4
  double x = 0.0, xdot = 0.0;
  stepResponse(8.0, 1.0, 0.2, x, xdot);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f.value()[i], u[i] * x, 1e-4 * std::abs(u[i]));
    EXPECT_NEAR(f.rate()[i], u[i] * xdot, 1e-4 * std::abs(u[i]));
  }
  // (the response is mid-rise here, so the comparison has teeth)
  EXPECT_GT(x, 0.3);
  EXPECT_LT(x, 0.7);
}

TEST(CommandFilter, UnlimitedFilterWithZetaPointEightIsSecondOrderSystem) {
  // GIVEN filter 2's settings (wn = 40, zeta = 0.8, no limits) WHEN stepped THEN the analytic response at 0.05 s
  CommandFilter f(CommandFilterConfig{40.0, 0.8, Vec3::Constant(1e9), Vec3::Constant(1e9)}, kTs);
  f.reset(Vec3::Zero());
  for (int k = 0; k < 10; ++k) f.step(Vec3::Constant(1.0));
  double x = 0.0, xdot = 0.0;
  stepResponse(40.0, 0.8, 0.05, x, xdot);
  EXPECT_NEAR(f.value()[0], x, 1e-4);
  EXPECT_NEAR(f.rate()[0], xdot, 1e-4 * 40.0);  // rate scaled by wn: same relative accuracy
}

TEST(CommandFilter, ResetStartsAtRestAtClampedValue) {
  CommandFilterConfig cfg;
  cfg.magnitude_limit = Vec3::Constant(0.5);
  CommandFilter f(cfg, kTs);
  f.reset(Vec3(0.2, 3.0, -3.0));
  EXPECT_EQ(f.value(), Vec3(0.2, 0.5, -0.5));
  EXPECT_EQ(f.rate(), Vec3::Zero());
  // and holding the reset value keeps it there exactly
  f.step(Vec3(0.2, 0.5, -0.5));
  EXPECT_EQ(f.value(), Vec3(0.2, 0.5, -0.5));
}

}  // namespace
}  // namespace fcs
