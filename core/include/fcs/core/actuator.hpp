#pragma once
// Second-order, rate- and position-limited surface servos with a bias
// (spec: "Actuators"; airframe.md "Propulsion, actuators, uncertainty").
#include "fcs/core/types.hpp"

namespace fcs {

struct ActuatorConfig {
  double wn_radps = 100.0;
  double zeta = 0.75;
  double position_limit_rad = deg2rad(25.0);
  double rate_limit_radps = deg2rad(120.0);
  /// Surface deflection = servo position + bias; the position sensor does not see it.
  double bias_rad = deg2rad(0.3);
};

/// Servo states of the three surfaces: position d (rad) and internal rate v (rad/s).
struct ActuatorState {
  Vec3 d_rad = Vec3::Zero();
  Vec3 v_radps = Vec3::Zero();
};

/// d_dot = sat_rate(v); v_dot = wn^2 (sat_pos(u_cmd) - d) - 2 zeta wn v.
/// Returns [d_dot; v_dot] for the stacked state [d; v].
Eigen::Matrix<double, 6, 1> actuatorDerivative(const ActuatorConfig& c, const Eigen::Matrix<double, 6, 1>& dv,
                                               const Vec3& u_cmd_rad);

/// Mechanical stop: keeps d within the position limit (and stops v pushing past it).
void applyPositionStop(const ActuatorConfig& c, Eigen::Matrix<double, 6, 1>& dv);

}  // namespace fcs
