// Kinematics of the 6-DOF equations at a general attitude: position and Euler-angle rates.
#include <gtest/gtest.h>

#include <cmath>

#include "fcs/core/rigid_body.hpp"

namespace fcs {
namespace {

Mat3 rotX(double a) {
  Mat3 m;
  m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return m;
}
Mat3 rotY(double a) {
  Mat3 m;
  m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return m;
}
Mat3 rotZ(double a) {
  Mat3 m;
  m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}

TEST(RigidBody, PositionAndEulerRatesFollowTheZyxKinematicsAtAGeneralAttitude) {
  // GIVEN a banked, pitched, yawed state with sideslip and all three body rates (far from wings level,
  // where cos(theta) ~ 1 and small-angle errors hide)
  const Airframe af{AirframeConfig{}};
  Vec12 x = Vec12::Zero();
  x.segment<3>(rb::kU) = Vec3(21.0, 2.5, 3.0);
  x[rb::kPhi] = 0.6;
  x[rb::kTheta] = 0.7;
  x[rb::kPsi] = 2.2;
  x.segment<3>(rb::kP) = Vec3(0.3, -0.2, 0.25);
  x[rb::kPd] = -100.0;
  // WHEN its derivative is evaluated
  const Vec12 dx = rigidBodyDerivative(af, x, Vec3(0.01, -0.05, 0.02), 30.0);
  // THEN the NED position rate is the body velocity rotated by C_nb = Rz(psi) Ry(theta) Rx(phi)
  const Mat3 C_nb = rotZ(x[rb::kPsi]) * rotY(x[rb::kTheta]) * rotX(x[rb::kPhi]);
  const Vec3 v_ned = C_nb * x.segment<3>(rb::kU);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(dx[rb::kPn + i], v_ned[i], 1e-12) << i;
  // and the Euler rates map back to the body rates: omega_B = phi_dot e_x + Rx(phi)' (theta_dot e_y +
  // Ry(theta)' psi_dot e_z)
  const Vec3 omega = Vec3(dx[rb::kPhi], 0, 0) +
                     rotX(x[rb::kPhi]).transpose() *
                         (Vec3(0, dx[rb::kTheta], 0) + rotY(x[rb::kTheta]).transpose() * Vec3(0, 0, dx[rb::kPsi]));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(omega[i], x[rb::kP + i], 1e-12) << i;
  // (the attitude makes each Euler rate differ from its body rate by far more than the tolerance)
  EXPECT_GT(std::abs(dx[rb::kPsi] - x[rb::kR]), 0.1);
}

}  // namespace
}  // namespace fcs
