#include "fcs/core/bias_model.hpp"

#include <cmath>

namespace fcs {

VecB BiasModel::f(const VecB& x, const Vec3& u, const KnownInputs& k) const {
  const Vec5 xF = x.head<5>();
  const double p = x[bx::kP], q = x[bx::kQ], r = x[bx::kR];
  const double ca = std::cos(x[bx::kAlpha]), sa = std::sin(x[bx::kAlpha]);
  const double cb = std::cos(x[bx::kBeta]), sb = std::sin(x[bx::kBeta]);
  const double cphi = std::cos(k.phi_rad), sphi = std::sin(k.phi_rad);
  const double cth = std::cos(k.theta_rad), sth = std::sin(k.theta_rad);
  VecB dx = VecB::Zero();
  dx.head<5>() = attitude_.f(xF, u, k) + x.segment<5>(bx::kDAlpha);
  // Euler kinematics (ZYX), the plant's (rigid_body.cpp), with the phi disturbance state.
  dx[bx::kPhi] = p + (q * sphi + r * cphi) * sth / cth + x[bx::kDPhi];
  dx[bx::kTheta] = q * cphi - r * sphi;
  dx[bx::kPsi] = (q * sphi + r * cphi) / cth;
  // h_dot = -(C_nb v_B)_z with v_B = V [ca cb, sb, sa cb] (rigid_body.cpp bodyVelocity).
  dx[bx::kH] = k.V_mps * (sth * ca * cb - sb * sphi * cth - sa * cb * cphi * cth);
  return dx;
}

BiasModelJacobian BiasModel::jacobian(const VecB& x, const Vec3& u, const KnownInputs& k) const {
  const AttitudeModelJacobian a = attitude_.jacobian(x.head<5>(), u, k);
  const double ca = std::cos(x[bx::kAlpha]), sa = std::sin(x[bx::kAlpha]);
  const double cb = std::cos(x[bx::kBeta]), sb = std::sin(x[bx::kBeta]);
  const double cphi = std::cos(k.phi_rad), sphi = std::sin(k.phi_rad);
  const double cth = std::cos(k.theta_rad), sth = std::sin(k.theta_rad);
  const double V = k.V_mps;
  BiasModelJacobian j;
  j.F.setZero();
  j.Gu.setZero();
  j.F.topLeftCorner<5, 5>() = a.F;
  j.F.block<5, 5>(0, bx::kDAlpha).setIdentity();
  j.Gu.topRows<5>() = a.Gu;
  j.F(bx::kPhi, bx::kP) = 1.0;
  j.F(bx::kPhi, bx::kQ) = sphi * sth / cth;
  j.F(bx::kPhi, bx::kR) = cphi * sth / cth;
  j.F(bx::kPhi, bx::kDPhi) = 1.0;
  j.F(bx::kTheta, bx::kQ) = cphi;
  j.F(bx::kTheta, bx::kR) = -sphi;
  j.F(bx::kPsi, bx::kQ) = sphi / cth;
  j.F(bx::kPsi, bx::kR) = cphi / cth;
  j.F(bx::kH, bx::kAlpha) = V * (-sth * sa * cb - ca * cb * cphi * cth);
  j.F(bx::kH, bx::kBeta) = V * (-sth * ca * sb - cb * sphi * cth + sa * sb * cphi * cth);
  return j;
}

MatBmB BiasModel::H() {
  MatBmB H = MatBmB::Zero();
  H.leftCols<bx::kMeas>().setIdentity();  // channels alpha .. h are states 0 .. 8
  H(bx::kAlpha, bx::kBAlpha) = 1.0;
  H(bx::kBeta, bx::kBBeta) = 1.0;
  H(bx::kQ, bx::kBQ) = 1.0;
  H(bx::kR, bx::kBR) = 1.0;
  return H;
}

}  // namespace fcs
