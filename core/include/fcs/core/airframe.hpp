#pragma once
// Airframe: geometry, mass properties and the linear aerodynamic model of
// spec/airframe.md (UMN Ultra Stick 25e derivatives, scaled airframe).
#include "fcs/core/types.hpp"

namespace fcs {

/// Nondimensional aerodynamic derivatives, per rad (airframe.md, "Aerodynamic model").
/// CL_alphadot is not modelled: it is 0 for this airframe.
struct AeroCoefficients {
  double CL0 = 0.1086, CLa = 4.58, CLq = 6.1639, CLde = 0.0983;
  double CD_vis = 0.0434, oswald_e = 0.75, CL_minD = 0.23;
  double CDde = 0.0135, CDda = 0.0302, CDdr = 0.0303;  ///< multiply |delta|
  double CYb = -0.4889, CYp = -0.0375, CYr = 0.15, CYda = 0.0, CYdr = 0.1913;
  double Clb = -0.0545, Clp = -0.4496, Clr = 0.1086, Clda = 0.1646, Cldr = 0.0115;
  double Cm0 = -0.0278, Cma = -0.723, Cmq = -13.5664, Cmde = -0.8488;
  double Cnb = 0.0723, Cnp = 0.118, Cnr = -0.1833, Cnda = -0.0574, Cndr = -0.1811;
};

/// Geometry, mass, inertia and atmosphere of the reference (scaled) airframe.
struct AirframeConfig {
  double b_m = 3.1;         ///< span
  double S_m2 = 1.8;        ///< wing area
  double cbar_m = 0.58;     ///< mean aerodynamic chord
  double mass_kg = 28.0;
  double Ixx_kgm2 = 6.0898, Iyy_kgm2 = 6.6437, Izz_kgm2 = 13.0841;
  double Ixz_kgm2 = 1.1923;  ///< J = [[Ixx,0,-Ixz],[0,Iyy,0],[-Ixz,0,Izz]]
  double rho_kgm3 = 1.225;
  double g_mps2 = 9.81;
  /// Aerodynamic reference point on body x relative to the CG (m, + forward).
  /// 0 for the reference airframe; -0.0045 reproduces UMN's set-up.
  double aero_ref_x_m = 0.0;
  AeroCoefficients aero;
};

/// Uncertainty: the plant uses C_act = scale * C_nom per coefficient group
/// (spec: "Uncertainty", C_act = (1 + F) C_nom).
struct AeroScale {
  double CL = 1.0, CD = 1.0, CY = 1.0, Cl = 1.0, Cm = 1.0, Cn = 1.0;
  static AeroScale uniform(double F) { return {1 + F, 1 + F, 1 + F, 1 + F, 1 + F, 1 + F}; }
};

/// Total aerodynamic coefficients at one flight condition (already scaled).
struct AeroCoeffs {
  double CL, CD, CY, Cl, Cm, Cn;
};

/// Aerodynamic force (body axes, N) and moment about the CG (body axes, N m).
struct AeroWrench {
  Vec3 F_B;
  Vec3 M_B;
};

/// Direction cosines of the wind axes expressed in body axes: columns x_w, y_w, z_w.
Mat3 windToBody(double alpha_rad, double beta_rad);

class Airframe {
 public:
  explicit Airframe(const AirframeConfig& config, const AeroScale& scale = {});

  const AirframeConfig& config() const { return config_; }
  const AeroScale& scale() const { return scale_; }
  double aspectRatio() const { return config_.b_m * config_.b_m / config_.S_m2; }
  const Mat3& inertia() const { return J_; }
  const Mat3& inertiaInv() const { return Jinv_; }

  /// Coefficients at airspeed V, incidence alpha/beta, body rates omega_B and
  /// surface deflections delta (rad, [a e r]).
  AeroCoeffs coefficients(double V_mps, double alpha_rad, double beta_rad, const Vec3& omega_B,
                          const Vec3& delta_rad) const;

  /// Force and moment about the CG from the coefficients (drag, side force and
  /// lift along -x_w, +y_w, -z_w; moments transferred from the reference point).
  AeroWrench wrench(double V_mps, double alpha_rad, double beta_rad, const AeroCoeffs& c) const;

  /// Dynamic pressure (Pa).
  double qbar(double V_mps) const { return 0.5 * config_.rho_kgm3 * V_mps * V_mps; }

 private:
  AirframeConfig config_;
  AeroScale scale_;
  Mat3 J_, Jinv_;
};

}  // namespace fcs
