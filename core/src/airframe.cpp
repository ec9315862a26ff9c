#include "fcs/core/airframe.hpp"

#include <Eigen/LU>
#include <cmath>

namespace fcs {

Mat3 windToBody(double alpha, double beta) {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double cb = std::cos(beta), sb = std::sin(beta);
  Mat3 C;
  // columns: x_w, y_w, z_w in body axes
  C << ca * cb, -ca * sb, -sa,
       sb,       cb,      0.0,
       sa * cb, -sa * sb, ca;
  return C;
}

Airframe::Airframe(const AirframeConfig& config, const AeroScale& scale) : config_(config), scale_(scale) {
  J_ << config.Ixx_kgm2, 0.0, -config.Ixz_kgm2,
        0.0, config.Iyy_kgm2, 0.0,
        -config.Ixz_kgm2, 0.0, config.Izz_kgm2;
  Jinv_ = J_.inverse();
}

AeroCoeffs Airframe::coefficients(double V, double alpha, double beta, const Vec3& omega_B,
                                  const Vec3& delta) const {
  const AeroCoefficients& a = config_.aero;
  const double b = config_.b_m, c = config_.cbar_m;
  const double p_hat = omega_B.x() * b / (2.0 * V);
  const double q_hat = omega_B.y() * c / (2.0 * V);
  const double r_hat = omega_B.z() * b / (2.0 * V);
  const double da = delta[surf::kAileron], de = delta[surf::kElevator], dr = delta[surf::kRudder];

  AeroCoeffs k;
  k.CL = scale_.CL * (a.CL0 + a.CLa * alpha + a.CLq * q_hat + a.CLde * de);
  // airframe.md: the drag polar uses the same (scaled) CL.
  const double dCL = k.CL - a.CL_minD;
  k.CD = scale_.CD * (a.CD_vis + dCL * dCL / (kPi * aspectRatio() * a.oswald_e) + a.CDde * std::abs(de) +
                      a.CDda * std::abs(da) + a.CDdr * std::abs(dr));
  k.CY = scale_.CY * (a.CYb * beta + a.CYp * p_hat + a.CYr * r_hat + a.CYda * da + a.CYdr * dr);
  k.Cl = scale_.Cl * (a.Clb * beta + a.Clp * p_hat + a.Clr * r_hat + a.Clda * da + a.Cldr * dr);
  k.Cm = scale_.Cm * (a.Cm0 + a.Cma * alpha + a.Cmq * q_hat + a.Cmde * de);
  k.Cn = scale_.Cn * (a.Cnb * beta + a.Cnp * p_hat + a.Cnr * r_hat + a.Cnda * da + a.Cndr * dr);
  return k;
}

AeroWrench Airframe::wrench(double V, double alpha, double beta, const AeroCoeffs& k) const {
  const double qS = qbar(V) * config_.S_m2;
  const Vec3 F_W(-qS * k.CD, qS * k.CY, -qS * k.CL);
  AeroWrench w;
  w.F_B = windToBody(alpha, beta) * F_W;
  const Vec3 M_ref(qS * config_.b_m * k.Cl, qS * config_.cbar_m * k.Cm, qS * config_.b_m * k.Cn);
  const Vec3 r_ref(config_.aero_ref_x_m, 0.0, 0.0);
  w.M_B = M_ref + r_ref.cross(w.F_B);
  return w;
}

}  // namespace fcs
