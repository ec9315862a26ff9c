#pragma once
// The EKF's augmented model (issue 15): x_F = [alpha beta p q r] plus the
// noise-free channels phi theta psi h as states, random-walk model-error states
// d on the alpha beta p q r dynamics and on the phi kinematics, and the
// observable sensor biases b of alpha beta q r (docs/estimation.md: the p bias
// cannot be told from the phi-kinematics disturbance, so it is not a state).
//   x_F_dot   = f(x_F, u) + d_F                           (attitude_model.hpp)
//   phi_dot   = p + (q sin phi + r cos phi) tan theta + d_phi
//   theta_dot = q cos phi - r sin phi
//   psi_dot   = (q sin phi + r cos phi) / cos theta
//   h_dot     = V (sin theta ca cb - sb sin phi cos theta - sa cb cos phi cos theta)
//   d_dot = 0, b_dot = 0 (random walks)
//   y = [alpha + b_a, beta + b_b, p, q + b_q, r + b_r, phi, theta, psi, h]
// phi, theta, V and T in the trigonometric terms are the measured known inputs
// (noise-free channels), as in the 5-state model.
#include "fcs/core/attitude_model.hpp"

namespace fcs {

namespace bx {
/// Index of each state of the augmented filter.
enum Index : int {
  kAlpha = 0, kBeta, kP, kQ, kR,   // x_F
  kPhi, kTheta, kPsi, kH,          // the noise-free channels (rad, m)
  kDAlpha, kDBeta, kDP, kDQ, kDR,  // model error of the x_F dynamics (rad/s, rad/s^2)
  kDPhi,                           // model error of the phi kinematics (rad/s)
  kBAlpha, kBBeta, kBQ, kBR,       // sensor biases (rad, rad/s)
  kCount
};
/// Measurements: the sensor channels alpha .. psi and h (states kAlpha .. kH); V is a known input.
constexpr int kMeas = 9;
}  // namespace bx

using VecB = Eigen::Matrix<double, bx::kCount, 1>;
using MatB = Eigen::Matrix<double, bx::kCount, bx::kCount>;
using MatB3 = Eigen::Matrix<double, bx::kCount, 3>;
using VecBm = Eigen::Matrix<double, bx::kMeas, 1>;
using MatBm = Eigen::Matrix<double, bx::kMeas, bx::kMeas>;
using MatBmB = Eigen::Matrix<double, bx::kMeas, bx::kCount>;

struct BiasModelJacobian {
  MatB F;    ///< d f / d x
  MatB3 Gu;  ///< d f / d u
};

class BiasModel {
 public:
  explicit BiasModel(const AirframeConfig& nominal) : attitude_(nominal) {}

  VecB f(const VecB& x, const Vec3& u_rad, const KnownInputs& k) const;
  /// Analytic Jacobians of f (tested against finite differences).
  BiasModelJacobian jacobian(const VecB& x, const Vec3& u_rad, const KnownInputs& k) const;
  /// y = H x: the measurement is linear in the state.
  static MatBmB H();

  const AttitudeModel& attitude() const { return attitude_; }

 private:
  AttitudeModel attitude_;
};

}  // namespace fcs
