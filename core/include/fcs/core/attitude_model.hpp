#pragma once
// The nominal model of the fast states x_F = [alpha beta p q r] that the EKF
// and the controller share (spec: "EKF" model, "DTIBS controller" f1, g1).
// Airspeed V, phi, theta and thrust T are known inputs; u = surface deflections.
#include "fcs/core/airframe.hpp"

namespace fcs {

/// Inputs the model treats as known at a sample.
struct KnownInputs {
  double V_mps = 0.0, phi_rad = 0.0, theta_rad = 0.0, thrust_N = 0.0;
};

struct AttitudeModelJacobian {
  Mat5 F;   ///< d f / d x_F
  Mat53 Gu; ///< d f / d u (rows alpha, beta, p, q, r)
};

class AttitudeModel {
 public:
  explicit AttitudeModel(const AirframeConfig& nominal, const AeroScale& scale = {});

  /// x_F_dot = f(x_F, u): alpha_dot and beta_dot from the wind-axis force
  /// equations, p q r dot from Euler's moment equations (flat earth, V given).
  Vec5 f(const Vec5& xF, const Vec3& u_rad, const KnownInputs& k) const;

  /// Analytic Jacobians of f (tested against finite differences).
  AttitudeModelJacobian jacobian(const Vec5& xF, const Vec3& u_rad, const KnownInputs& k) const;

  /// Paper's f1 for x1 = [phi alpha beta]: gravity, thrust, lift CL0 + CLa alpha and
  /// side force CYb beta; no rate or surface terms (Assumption 1). Excludes g1 x2.
  Vec3 f1(const Vec3& x1, const KnownInputs& k) const;

  /// Paper's g1(x1, theta): x1_dot = f1 + g1 x2.
  static Mat3 g1(const Vec3& x1, double theta_rad);

  const Airframe& airframe() const { return airframe_; }

 private:
  Airframe airframe_;
};

}  // namespace fcs
