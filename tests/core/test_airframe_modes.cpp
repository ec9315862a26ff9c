// Airframe + 6-DOF + trim + linearisation, checked against UMN's own
// linearisation of the Ultra Stick 25e (airframe.md, last section).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "fcs/core/trim.hpp"
#include "test_support.hpp"

namespace fcs {
namespace {

// Tolerance rule for a UMN value printed with `last_digit` resolution: 1 % of
// the value, or half a unit of UMN's last printed digit where that is looser.
double umnTolerance(double umn_value, double last_digit) {
  return std::max(0.01 * std::abs(umn_value), 0.5 * last_digit);
}

struct UnscaledLinearization {
  TrimResult trim;
  Linearization lin;
  Modes modes;
};

UnscaledLinearization linearizeUnscaledAt17() {
  const Airframe airframe(test::ultraStick25eUnscaled());
  UnscaledLinearization out;
  out.trim = trimLevel(airframe, TrimCondition{17.0, 100.0});
  out.lin = linearize(airframe, out.trim);
  out.modes = classifyModes(out.lin.A);
  return out;
}

TEST(AirframeModes, UnscaledUltraStickTrimsLevelAt17mps) {
  // GIVEN the unscaled Ultra Stick 25e WHEN trimmed level at 17 m/s
  const UnscaledLinearization u = linearizeUnscaledAt17();
  // THEN the Newton solve converges to a true equilibrium with a small positive alpha and thrust
  EXPECT_TRUE(u.trim.converged);
  EXPECT_LT(u.trim.residual, 1e-9);
  EXPECT_GT(u.trim.alpha_rad, 0.0);
  EXPECT_LT(u.trim.alpha_rad, deg2rad(10.0));
  EXPECT_GT(u.trim.thrust_N, 0.0);
}

TEST(AirframeModes, UnscaledUltraStickReproducesUmnModes) {
  // GIVEN UMN's ValidatedDynamics.txt set-up (unscaled airframe, 17 m/s, 100 m, 4.5 mm aft reference point)
  // WHEN trimmed, linearised and the modes classified
  const Modes m = linearizeUnscaledAt17().modes;
  // THEN each re and im matches UMN to 1 % or half a unit of UMN's last printed digit, whichever is looser:
  //   short period -11.7 +/- 10.0i : 1 % (0.117, 0.100) is looser than 0.05
  //   roll         -16.1           : 1 % (0.161) is looser than 0.05
  //   Dutch roll   -1.84 +/- 5.29i : 1 % (0.0184, 0.0529) is looser than 0.005
  //   spiral       -0.009          : half a digit (0.0005) is looser than 1 % (0.00009)
  // The phugoid is excluded: UMN's thrust depends on airspeed (engine-speed state), ours is constant,
  // and the phugoid is dominated by exactly that speed dependence (UMN -0.159 +/- 0.641i).
  EXPECT_NEAR(m.short_period.re, -11.7, umnTolerance(-11.7, 0.1));
  EXPECT_NEAR(m.short_period.im, 10.0, umnTolerance(10.0, 0.1));
  EXPECT_NEAR(m.roll.re, -16.1, umnTolerance(-16.1, 0.1));
  EXPECT_NEAR(m.roll.im, 0.0, 1e-12);
  EXPECT_NEAR(m.dutch_roll.re, -1.84, umnTolerance(-1.84, 0.01));
  EXPECT_NEAR(m.dutch_roll.im, 5.29, umnTolerance(5.29, 0.01));
  EXPECT_NEAR(m.spiral.re, -0.009, umnTolerance(-0.009, 0.001));
  EXPECT_NEAR(m.spiral.im, 0.0, 1e-12);
}

TEST(AirframeModes, UnscaledUltraStickReproducesUmnControlColumns) {
  // GIVEN the same linearisation WHEN reading the primary control derivatives of B
  const Linearization lin = linearizeUnscaledAt17().lin;
  // THEN they match UMN's to 0.1 %
  EXPECT_NEAR(lin.B(rb::kQ, surf::kElevator), -133.7, 0.001 * 133.7);
  EXPECT_NEAR(lin.B(rb::kP, surf::kAileron), 156.46, 0.001 * 156.46);
  EXPECT_NEAR(lin.B(rb::kR, surf::kRudder), -82.04, 0.001 * 82.04);
}

TEST(AirframeModes, ModeFrequencyAndDampingDescribeTheirEigenvalue) {
  // GIVEN the unscaled Ultra Stick's modes at 17 m/s (all stable: re < 0)
  const Modes m = linearizeUnscaledAt17().modes;
  const std::pair<const char*, Mode> modes[] = {{"short period", m.short_period}, {"phugoid", m.phugoid},
                                                 {"roll", m.roll}, {"Dutch roll", m.dutch_roll},
                                                 {"spiral", m.spiral}};
  for (const auto& [name, mode] : modes) {
    // THEN the eigenvalue is re +- i im = wn (-zeta +- i sqrt(1 - zeta^2)): wn = |lambda| and a stable mode
    // has positive damping, 0 < zeta <= 1 (1 for a real root)
    ASSERT_LT(mode.re, 0.0) << name;
    EXPECT_NEAR(mode.wn, std::hypot(mode.re, mode.im), 1e-12 * mode.wn) << name;
    EXPECT_GT(mode.zeta, 0.0) << name;
    EXPECT_LE(mode.zeta, 1.0 + 1e-12) << name;
    EXPECT_NEAR(-mode.zeta * mode.wn, mode.re, 1e-12 * mode.wn) << name;
    EXPECT_NEAR(mode.wn * std::sqrt(std::max(0.0, 1.0 - mode.zeta * mode.zeta)), mode.im, 1e-9 * mode.wn) << name;
  }
}

TEST(AirframeModes, WingsLevelTrimDecouplesLongitudinalAndLateralDynamics) {
  // GIVEN the unscaled linearisation at wings-level, beta = 0 trim
  const Linearization lin = linearizeUnscaledAt17().lin;
  // THEN the longitudinal states [u w q theta] and lateral [v p r phi] do not couple (classifyModes relies on it)
  const int lon[] = {rb::kU, rb::kW, rb::kQ, rb::kTheta};
  const int lat[] = {rb::kV, rb::kP, rb::kR, rb::kPhi};
  for (int i : lon)
    for (int j : lat) {
      EXPECT_NEAR(lin.A(i, j), 0.0, 1e-6) << "A(" << i << "," << j << ")";
      EXPECT_NEAR(lin.A(j, i), 0.0, 1e-6) << "A(" << j << "," << i << ")";
    }
}

TEST(AirframeModes, ScaledUncertainAirframeTrimsAt22mps) {
  // GIVEN the reference (scaled) airframe with the +30 % coefficient uncertainty
  const Airframe airframe(AirframeConfig{}, AeroScale::uniform(0.3));
  // WHEN trimmed level at 22 m/s, 100 m
  const TrimResult t = trimLevel(airframe, TrimCondition{22.0, 100.0});
  // THEN it converges with a residual below 1e-9, and the state really is an equilibrium
  EXPECT_TRUE(t.converged);
  EXPECT_LT(t.residual, 1e-9);
  const Vec12 dx = rigidBodyDerivative(airframe, t.x, t.surface_rad, t.thrust_N);
  EXPECT_LT(dx.segment<3>(rb::kU).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(dx.segment<3>(rb::kP).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(dx[rb::kPd], 0.0, 1e-9);  // level: no climb rate
  EXPECT_NEAR(t.x[rb::kTheta], t.alpha_rad, 1e-15);
  EXPECT_NEAR(t.x[rb::kPd], -100.0, 1e-12);
}

}  // namespace
}  // namespace fcs
