#pragma once
// Level, wings-level, beta = 0 trim and 12-state linearisation with modes.
#include "fcs/core/plant.hpp"

namespace fcs {

struct TrimCondition {
  double V_mps = 22.0;
  double h_m = 100.0;
};

struct TrimResult {
  double V_mps = 0.0, alpha_rad = 0.0, theta_rad = 0.0;
  Vec3 surface_rad = Vec3::Zero();  ///< trimmed actual deflections [a e r]
  double thrust_N = 0.0;
  Vec12 x = Vec12::Zero();          ///< rigid-body trim state
  double residual = 0.0;            ///< max |derivative| of u v w p q r at the solution
  int iterations = 0;
  bool converged = false;
};

/// Newton solve of [u_dot w_dot q_dot p_dot r_dot] = 0 for [alpha, de, T, da, dr]
/// with phi = 0, beta = 0, theta = alpha, zero rates. No disturbance.
TrimResult trimLevel(const Airframe& airframe, const TrimCondition& condition);

/// Plant state that starts in equilibrium: each servo 'bias' short of the
/// trimmed surface deflection, servo rates zero (spec: "Trim").
PlantState trimPlantState(const TrimResult& trim, const ActuatorConfig& actuator);

struct Linearization {
  Mat12 A;     ///< d(x_dot)/dx at trim
  Mat12x3 B;   ///< d(x_dot)/d(delta) at trim (surface deflections)
};

/// Central finite differences of rigidBodyDerivative about the trim point.
Linearization linearize(const Airframe& airframe, const TrimResult& trim);

struct Mode {
  double re = 0.0, im = 0.0;  ///< eigenvalue (im >= 0 reported)
  double wn = 0.0, zeta = 0.0;
};

struct Modes {
  Mode short_period, phugoid, roll, dutch_roll, spiral;
};

/// Eigenvalues of the longitudinal [u w q theta] and lateral [v p r phi]
/// blocks of A (decoupled at wings-level trim), sorted into the classic modes:
/// the faster longitudinal pair is the short period, the slower the phugoid;
/// the lateral complex pair is the Dutch roll, the faster real root the roll
/// subsidence, the slower the spiral.
Modes classifyModes(const Mat12& A);

}  // namespace fcs
