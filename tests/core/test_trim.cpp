// Level trim: the converged flag means what it says (issue 15 item 5: a trim that falsely
// reported convergence went unnoticed).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fcs/core/trim.hpp"

namespace fcs {
namespace {

// The level, wings-level, beta = 0 state the trim describes, built here from its definition
// (theta = alpha, zero rates, body velocity from V and alpha, altitude h) rather than taken from t.x.
Vec12 levelStateOf(const TrimResult& t, double h_m) {
  Vec12 x = Vec12::Zero();
  x.segment<3>(rb::kU) = Vec3(t.V_mps * std::cos(t.alpha_rad), 0.0, t.V_mps * std::sin(t.alpha_rad));
  x[rb::kTheta] = t.alpha_rad;
  x[rb::kPd] = -h_m;
  return x;
}

// Largest |d/dt| of u v w p q r at the trim's surfaces and thrust, from the 6-DOF equations
// evaluated on that independently built state: 0 at a true equilibrium; NaN when there is no state.
double equilibriumDefect(const Airframe& af, const TrimResult& t, double h_m) {
  const Vec12 dx = rigidBodyDerivative(af, levelStateOf(t, h_m), t.surface_rad, t.thrust_N);
  double worst = 0.0;
  for (int i : {rb::kU, rb::kV, rb::kW, rb::kP, rb::kQ, rb::kR}) {
    if (!std::isfinite(dx[i])) return std::numeric_limits<double>::quiet_NaN();
    worst = std::max(worst, std::abs(dx[i]));
  }
  return worst;
}

TEST(Trim, ConvergedTrimIsAnEquilibriumOfTheIndependentlyEvaluatedRigidBody) {
  // GIVEN the reference airframe, nominal and with the campaign's +-30 % aero scaling, over its speed range
  for (const double F : {-0.3, 0.0, 0.3}) {
    const Airframe af(AirframeConfig{}, AeroScale::uniform(F));
    for (const double V : {14.0, 17.0, 22.0, 30.0}) {
      // WHEN trimmed level
      const TrimResult t = trimLevel(af, TrimCondition{V, 100.0});
      // THEN it reports convergence, with a residual below its own acceptance tolerance (1e-9)
      ASSERT_TRUE(t.converged) << "F " << F << " V " << V;
      EXPECT_LT(t.residual, 1e-9) << "F " << F << " V " << V;
      // and the state it describes is an equilibrium of the 6-DOF equations evaluated here
      EXPECT_LT(equilibriumDefect(af, t, 100.0), 1e-9) << "F " << F << " V " << V;
      EXPECT_LT((t.x - levelStateOf(t, 100.0)).cwiseAbs().maxCoeff(), 1e-12) << "F " << F << " V " << V;
      // and the forces balance in the horizontal and vertical (flight path level, theta = alpha):
      // thrust cos(alpha) = drag, lift + thrust sin(alpha) = weight
      const AirframeConfig& c = af.config();
      const AeroCoeffs k = af.coefficients(V, t.alpha_rad, 0.0, Vec3::Zero(), t.surface_rad);
      const double qS = 0.5 * c.rho_kgm3 * V * V * c.S_m2;
      EXPECT_NEAR(t.thrust_N * std::cos(t.alpha_rad), qS * k.CD, 1e-6) << "F " << F << " V " << V;
      EXPECT_NEAR(qS * k.CL + t.thrust_N * std::sin(t.alpha_rad), c.mass_kg * c.g_mps2, 1e-6)
          << "F " << F << " V " << V;
    }
  }
}

TEST(Trim, UnreachableConditionsReportNotConverged) {
  // GIVEN conditions with no level equilibrium
  struct Case {
    const char* what;
    AirframeConfig config;
    double V;
  };
  AirframeConfig no_pitch_control;  // nose-down Cm0 that neither alpha (Cma = 0) nor the elevator (Cmde = 0) can cancel
  no_pitch_control.aero.Cma = 0.0;
  no_pitch_control.aero.Cmde = 0.0;
  ASSERT_NE(no_pitch_control.aero.Cm0, 0.0);
  const Case cases[] = {
      {"no airspeed: no aerodynamic force to hold the weight", AirframeConfig{}, 0.0},
      {"1 mm/s, far below stall: lift coefficient ~1e8 needed", AirframeConfig{}, 1e-3},
      {"no pitch control: q_dot = qS c Cm0 / Iyy != 0 at every alpha, de", no_pitch_control, 22.0},
  };
  for (const Case& c : cases) {
    const Airframe af(c.config);
    // WHEN trimmed
    const TrimResult t = trimLevel(af, TrimCondition{c.V, 100.0});
    // THEN the solve reports that it did not converge, and indeed what it returns is no equilibrium
    EXPECT_FALSE(t.converged) << c.what;
    EXPECT_FALSE(equilibriumDefect(af, t, 100.0) < 1e-9) << c.what;
  }
}

// A level flight: the nose ahead of the velocity and the propeller pushing.
bool isLevelFlight(const TrimResult& t) { return std::abs(t.alpha_rad) < 0.5 * kPi && t.thrust_N >= 0.0; }

TEST(Trim, ConvergedFlagAgreesWithTheIndependentEquilibriumCheckAcrossSpeeds) {
  // GIVEN speeds from none to far beyond the envelope (the solve is not told which are flyable)
  const Airframe af{AirframeConfig{}};
  int converged = 0, not_converged = 0;
  for (const double V : {0.0, 1e-3, 0.01, 0.1, 1.0, 2.0, 8.0, 22.0, 60.0, 150.0}) {
    // WHEN trimmed
    const TrimResult t = trimLevel(af, TrimCondition{V, 100.0});
    // THEN converged is true exactly when the returned state is an equilibrium to 1e-9 (the solve's
    // tolerance) by the 6-DOF equations evaluated here, and a level flight
    const double defect = equilibriumDefect(af, t, 100.0);
    EXPECT_EQ(t.converged, defect < 1e-9 && isLevelFlight(t))
        << "V " << V << " defect " << defect << " alpha " << t.alpha_rad << " rad, T " << t.thrust_N << " N";
    (t.converged ? converged : not_converged)++;
  }
  // (both outcomes occur, so the check has teeth either way)
  EXPECT_GT(converged, 0);
  EXPECT_GT(not_converged, 0);
}

TEST(Trim, EquationRootsFarBelowStallAreNoTrim) {
  // GIVEN speeds far below stall, where Newton finds roots of the equations that fly no aircraft
  // (seen: 0.1 m/s gave alpha 5440 rad with -275 N of thrust, 1 m/s alpha 55 rad with -282 N)
  const Airframe af{AirframeConfig{}};
  for (const double V : {0.1, 1.0}) {
    // WHEN trimmed
    const TrimResult t = trimLevel(af, TrimCondition{V, 100.0});
    // THEN the result is not called converged, whatever its residual
    EXPECT_FALSE(t.converged) << "V " << V << " alpha " << t.alpha_rad << " rad, T " << t.thrust_N << " N";
  }
}

}  // namespace
}  // namespace fcs
