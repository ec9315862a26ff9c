// Second-order command filter with magnitude and rate limits (Farrell).
#include <gtest/gtest.h>

#include <cmath>

#include "fcs/core/command_filter.hpp"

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

TEST(CommandFilter, RespectsMagnitudeAndRateLimits) {
  // GIVEN filter 1's limits: |.| <= (60, 15, 10) deg, rate <= (60, 30, 30) deg/s
  const Vec3 mag(deg2rad(60), deg2rad(15), deg2rad(10)), rate(deg2rad(60), deg2rad(30), deg2rad(30));
  CommandFilter f(CommandFilterConfig{8.0, 1.0, mag, rate}, kTs);
  f.reset(Vec3::Zero());
  const double margin = 1e-12;
  Vec3 prev = f.value();
  Vec3 max_value = Vec3::Zero(), max_rate = Vec3::Zero(), max_fd_rate = Vec3::Zero();
  // WHEN driven by large steps back and forth and a large, fast sine
  for (int k = 0; k < 4000; ++k) {
    const double t = k * kTs;
    Vec3 u;
    const double square = std::fmod(t, 4.0) < 2.0 ? 1.0 : -1.0;
    u << 3.0 * square, 2.0 * std::sin(2.0 * kPi * 0.3 * t), -1.0 * square + 0.5 * std::sin(2.0 * kPi * 3.0 * t);
    f.step(u);
    // THEN the output never exceeds the magnitude limit and its rate (reported and actual) never
    // exceeds the rate limit by more than a numeric margin
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(f.value()[i]), mag[i] + margin) << "k = " << k << ", channel " << i;
      EXPECT_LE(std::abs(f.rate()[i]), rate[i] * (1.0 + 1e-9)) << "k = " << k << ", channel " << i;
      EXPECT_LE(std::abs(f.value()[i] - prev[i]) / kTs, rate[i] * (1.0 + 1e-9)) << "k = " << k << ", channel " << i;
    }
    max_value = max_value.cwiseMax(f.value().cwiseAbs());
    max_rate = max_rate.cwiseMax(f.rate().cwiseAbs());
    max_fd_rate = max_fd_rate.cwiseMax((f.value() - prev).cwiseAbs() / kTs);
    prev = f.value();
  }
  // and both limits were actually reached (the test is not vacuous)
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(max_value[i], 0.99 * mag[i]) << "channel " << i;
    EXPECT_GT(max_rate[i], 0.99 * rate[i]) << "channel " << i;
    EXPECT_GT(max_fd_rate[i], 0.95 * rate[i]) << "channel " << i;
  }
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
