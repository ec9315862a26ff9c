#include "fcs/core/rigid_body.hpp"

#include <cmath>

namespace fcs {

AirData airData(const Vec3& v_B) {
  const double V = v_B.norm();
  return {V, std::atan2(v_B.z(), v_B.x()), std::asin(v_B.y() / V)};
}

Vec3 bodyVelocity(double V, double alpha, double beta) {
  return {V * std::cos(alpha) * std::cos(beta), V * std::sin(beta), V * std::sin(alpha) * std::cos(beta)};
}

Vec12 rigidBodyDerivative(const Airframe& airframe, const Vec12& x, const Vec3& delta, double thrust_N,
                          const AttitudeDisturbance& disturbance) {
  const AirframeConfig& cfg = airframe.config();
  const Vec3 v_B = x.segment<3>(rb::kU);
  const Vec3 omega_B = x.segment<3>(rb::kP);
  const double phi = x[rb::kPhi], theta = x[rb::kTheta], psi = x[rb::kPsi];
  const double cphi = std::cos(phi), sphi = std::sin(phi);
  const double cth = std::cos(theta), sth = std::sin(theta), tth = std::tan(theta);
  const double cpsi = std::cos(psi), spsi = std::sin(psi);

  const AirData air = airData(v_B);
  const AeroCoeffs k = airframe.coefficients(air.V_mps, air.alpha_rad, air.beta_rad, omega_B, delta);
  const AeroWrench aero = airframe.wrench(air.V_mps, air.alpha_rad, air.beta_rad, k);

  const Vec3 g_B(-sth, sphi * cth, cphi * cth);
  Vec3 accel_B = aero.F_B / cfg.mass_kg + cfg.g_mps2 * g_B + Vec3(thrust_N / cfg.mass_kg, 0.0, 0.0);
  // Disturbance on alpha_dot / beta_dot as acceleration along z_w / y_w:
  // alpha_dot = ... + a.z_w / (V cos beta), beta_dot = ... + a.y_w / V.
  const Mat3 C_bw = windToBody(air.alpha_rad, air.beta_rad);
  accel_B += disturbance.d1_radps[att::kAlpha] * air.V_mps * std::cos(air.beta_rad) * C_bw.col(2) +
             disturbance.d1_radps[att::kBeta] * air.V_mps * C_bw.col(1);

  Vec12 dx;
  // Position: NED velocity = C_nb * v_B (ZYX Euler).
  Mat3 C_nb;
  C_nb << cth * cpsi, sphi * sth * cpsi - cphi * spsi, cphi * sth * cpsi + sphi * spsi,
          cth * spsi, sphi * sth * spsi + cphi * cpsi, cphi * sth * spsi - sphi * cpsi,
          -sth,       sphi * cth,                      cphi * cth;
  dx.segment<3>(rb::kPn) = C_nb * v_B;
  dx.segment<3>(rb::kU) = accel_B - omega_B.cross(v_B);
  const double p = omega_B.x(), q = omega_B.y(), r = omega_B.z();
  dx[rb::kPhi] = p + (q * sphi + r * cphi) * tth + disturbance.d1_radps[att::kPhi];
  dx[rb::kTheta] = q * cphi - r * sphi;
  dx[rb::kPsi] = (q * sphi + r * cphi) / cth;
  const Mat3& J = airframe.inertia();
  dx.segment<3>(rb::kP) = airframe.inertiaInv() * (aero.M_B - omega_B.cross(J * omega_B));
  return dx;
}

}  // namespace fcs
