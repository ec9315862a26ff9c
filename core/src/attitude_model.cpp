#include "fcs/core/attitude_model.hpp"

#include <cmath>

namespace fcs {
namespace {

using Grad = Eigen::Matrix<double, 1, 8>;  // d/d[alpha beta p q r da de dr]

double sgn(double x) { return (x > 0.0) - (x < 0.0); }

Mat3 crossMatrix(const Vec3& w) {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

}  // namespace

AttitudeModel::AttitudeModel(const AirframeConfig& nominal, const AeroScale& scale) : airframe_(nominal, scale) {}

Vec5 AttitudeModel::f(const Vec5& xF, const Vec3& u, const KnownInputs& k) const {
  const AirframeConfig& cfg = airframe_.config();
  const double alpha = xF[xf::kAlpha], beta = xF[xf::kBeta];
  const Vec3 omega = xF.tail<3>();
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double cphi = std::cos(k.phi_rad), sphi = std::sin(k.phi_rad);
  const double cth = std::cos(k.theta_rad), sth = std::sin(k.theta_rad);
  const double m = cfg.mass_kg, g = cfg.g_mps2, V = k.V_mps;

  const AeroCoeffs c = airframe_.coefficients(V, alpha, beta, omega, u);
  const AeroWrench w = airframe_.wrench(V, alpha, beta, c);
  const double qS = airframe_.qbar(V) * cfg.S_m2;

  const double Fz_w = -qS * c.CL - k.thrust_N * sa + m * g * (ca * cphi * cth + sa * sth);
  const double Fy_w = qS * c.CY - k.thrust_N * ca * sb + m * g * (cb * sphi * cth + sb * (ca * sth - sa * cphi * cth));

  Vec5 dx;
  dx[xf::kAlpha] = omega.y() - std::tan(beta) * (omega.x() * ca + omega.z() * sa) + Fz_w / (m * V * cb);
  dx[xf::kBeta] = omega.x() * sa - omega.z() * ca + Fy_w / (m * V);
  dx.tail<3>() = airframe_.inertiaInv() * (w.M_B - omega.cross(airframe_.inertia() * omega));
  return dx;
}

AttitudeModelJacobian AttitudeModel::jacobian(const Vec5& xF, const Vec3& u, const KnownInputs& k) const {
  const AirframeConfig& cfg = airframe_.config();
  const AeroCoefficients& a = cfg.aero;
  const AeroScale& s = airframe_.scale();
  const double alpha = xF[xf::kAlpha], beta = xF[xf::kBeta];
  const Vec3 omega = xF.tail<3>();
  const double p = omega.x(), r = omega.z();
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double tb = std::tan(beta);
  const double cphi = std::cos(k.phi_rad), sphi = std::sin(k.phi_rad);
  const double cth = std::cos(k.theta_rad), sth = std::sin(k.theta_rad);
  const double m = cfg.mass_kg, g = cfg.g_mps2, V = k.V_mps, T = k.thrust_N;
  const double b = cfg.b_m, cbar = cfg.cbar_m;
  const double qS = airframe_.qbar(V) * cfg.S_m2;
  const AeroCoeffs c = airframe_.coefficients(V, alpha, beta, omega, u);

  // Coefficient gradients over z = [alpha beta p q r da de dr].
  const double kb = b / (2.0 * V), kc = cbar / (2.0 * V);
  Grad dCL, dCY, dCD, dCl, dCm, dCn;
  dCL << a.CLa, 0, 0, a.CLq * kc, 0, 0, a.CLde, 0;
  dCL *= s.CL;
  dCY << 0, a.CYb, a.CYp * kb, 0, a.CYr * kb, a.CYda, 0, a.CYdr;
  dCY *= s.CY;
  dCD = s.CD * 2.0 * (c.CL - a.CL_minD) / (kPi * airframe_.aspectRatio() * a.oswald_e) * dCL;
  dCD(5) += s.CD * a.CDda * sgn(u[surf::kAileron]);
  dCD(6) += s.CD * a.CDde * sgn(u[surf::kElevator]);
  dCD(7) += s.CD * a.CDdr * sgn(u[surf::kRudder]);
  dCl << 0, a.Clb, a.Clp * kb, 0, a.Clr * kb, a.Clda, 0, a.Cldr;
  dCl *= s.Cl;
  dCm << a.Cma, 0, 0, a.Cmq * kc, 0, 0, a.Cmde, 0;
  dCm *= s.Cm;
  dCn << 0, a.Cnb, a.Cnp * kb, 0, a.Cnr * kb, a.Cnda, 0, a.Cndr;
  dCn *= s.Cn;

  Eigen::Matrix<double, 5, 8> D = Eigen::Matrix<double, 5, 8>::Zero();

  // alpha_dot = q - tan(beta)(p ca + r sa) + Fz_w / (m V cb)
  const double Fz_w = -qS * c.CL - T * sa + m * g * (ca * cphi * cth + sa * sth);
  D.row(0) = -qS * dCL / (m * V * cb);
  D(0, 0) += tb * (p * sa - r * ca) + (-T * ca + m * g * (-sa * cphi * cth + ca * sth)) / (m * V * cb);
  D(0, 1) += -(p * ca + r * sa) / (cb * cb) + Fz_w * sb / (m * V * cb * cb);
  D(0, 2) += -tb * ca;
  D(0, 3) += 1.0;
  D(0, 4) += -tb * sa;

  // beta_dot = p sa - r ca + Fy_w / (m V)
  D.row(1) = qS * dCY / (m * V);
  D(1, 0) += p * ca + r * sa + (T * sa * sb + m * g * sb * (-sa * sth - ca * cphi * cth)) / (m * V);
  D(1, 1) += (-T * ca * cb + m * g * (-sb * sphi * cth + cb * (ca * sth - sa * cphi * cth))) / (m * V);
  D(1, 2) += sa;
  D(1, 4) += -ca;

  // omega_dot = J^-1 (M - omega x J omega), M = qS [b Cl, c Cm, b Cn] + r_ref x F_B
  Eigen::Matrix<double, 3, 8> dM;
  dM.row(0) = qS * b * dCl;
  dM.row(1) = qS * cbar * dCm;
  dM.row(2) = qS * b * dCn;
  if (cfg.aero_ref_x_m != 0.0) {
    const Vec3 F_W(-qS * c.CD, qS * c.CY, -qS * c.CL);
    Eigen::Matrix<double, 3, 8> dF_W;
    dF_W.row(0) = -qS * dCD;
    dF_W.row(1) = qS * dCY;
    dF_W.row(2) = -qS * dCL;
    Mat3 dC_da, dC_db;
    dC_da << -sa * cb, sa * sb, -ca, 0, 0, 0, ca * cb, -ca * sb, -sa;
    dC_db << -ca * sb, -ca * cb, 0, cb, -sb, 0, -sa * sb, -sa * cb, 0;
    Eigen::Matrix<double, 3, 8> dF_B = windToBody(alpha, beta) * dF_W;
    dF_B.col(0) += dC_da * F_W;
    dF_B.col(1) += dC_db * F_W;
    dM += crossMatrix(Vec3(cfg.aero_ref_x_m, 0.0, 0.0)) * dF_B;
  }
  const Mat3& J = airframe_.inertia();
  Eigen::Matrix<double, 3, 8> dOmega = dM;
  dOmega.middleCols<3>(2) -= crossMatrix(omega) * J - crossMatrix(J * omega);
  D.bottomRows<3>() = airframe_.inertiaInv() * dOmega;

  AttitudeModelJacobian jac;
  jac.F = D.leftCols<5>();
  jac.Gu = D.rightCols<3>();
  return jac;
}

Vec3 AttitudeModel::f1(const Vec3& x1, const KnownInputs& k) const {
  const AirframeConfig& cfg = airframe_.config();
  const double alpha = x1[att::kAlpha], beta = x1[att::kBeta];
  const double ca = std::cos(alpha), sa = std::sin(alpha), cb = std::cos(beta), sb = std::sin(beta);
  const double cphi = std::cos(x1[att::kPhi]), sphi = std::sin(x1[att::kPhi]);
  const double cth = std::cos(k.theta_rad), sth = std::sin(k.theta_rad);
  const double m = cfg.mass_kg, g = cfg.g_mps2, V = k.V_mps;
  const AeroCoeffs c = airframe_.coefficients(V, alpha, beta, Vec3::Zero(), Vec3::Zero());
  const double qS = airframe_.qbar(V) * cfg.S_m2;
  const double Fz_w = -qS * c.CL - k.thrust_N * sa + m * g * (ca * cphi * cth + sa * sth);
  const double Fy_w = qS * c.CY - k.thrust_N * ca * sb + m * g * (cb * sphi * cth + sb * (ca * sth - sa * cphi * cth));
  return {0.0, Fz_w / (m * V * cb), Fy_w / (m * V)};
}

Mat3 AttitudeModel::g1(const Vec3& x1, double theta) {
  const double phi = x1[att::kPhi], alpha = x1[att::kAlpha], beta = x1[att::kBeta];
  const double tth = std::tan(theta), tb = std::tan(beta);
  Mat3 G;
  G << 1.0, std::sin(phi) * tth, std::cos(phi) * tth,
       -std::cos(alpha) * tb, 1.0, -std::sin(alpha) * tb,
       std::sin(alpha), 0.0, -std::cos(alpha);
  return G;
}

}  // namespace fcs
