#pragma once
// Flat-earth 6-DOF rigid-body equations in body axes (spec: "Plant").
#include "fcs/core/airframe.hpp"

namespace fcs {

/// Constant disturbance d1 on the first subsystem (spec: "Disturbance"), rad/s
/// added to phi_dot, alpha_dot and beta_dot. phi_dot gets it in the Euler
/// kinematics; alpha_dot and beta_dot get it through an equivalent body
/// acceleration normal to the velocity, so V_dot is unchanged.
struct AttitudeDisturbance {
  Vec3 d1_radps = Vec3::Zero();  ///< [phi_dot, alpha_dot, beta_dot]
};

/// Airspeed, incidence angles from body velocity (no wind).
struct AirData {
  double V_mps, alpha_rad, beta_rad;
};
AirData airData(const Vec3& v_B);

/// Body velocity from airspeed and incidence angles.
Vec3 bodyVelocity(double V_mps, double alpha_rad, double beta_rad);

/// d/dt of the 12 rigid-body states for surface deflections delta (rad) and
/// thrust T along body +x (N).
Vec12 rigidBodyDerivative(const Airframe& airframe, const Vec12& x, const Vec3& delta_rad, double thrust_N,
                          const AttitudeDisturbance& disturbance = {});

}  // namespace fcs
