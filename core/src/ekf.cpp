#include "fcs/core/ekf.hpp"

#include "fcs/core/kalman.hpp"

namespace fcs {

Ekf::Ekf(const EkfConfig& config, const AirframeConfig& nominal) : config_(config), model_(nominal) {
  R_ = config.sigma_meas.cwiseAbs2().asDiagonal();
  Qx_ = config.qx_factor * R_;
  Qu_ = Mat3::Identity() * config.qu_sigma_rad * config.qu_sigma_rad;
}

const EkfOutput& Ekf::step(const SensorSample& meas) {
  const Vec5 y = meas.xF();
  if (!out_.valid) {
    out_.x_hat = y;
    P_ = R_;
    out_.innovation.setZero();
    out_.nis = 0.0;
    out_.valid = true;
  } else {
    const double Ts = config_.Ts_s;
    const KnownInputs k{prev_.V(), prev_.euler()[0], prev_.euler()[1], prev_.thrust_N};
    const Vec3 u = prev_.servo();
    // Predict with the nonlinear model (spec: Phi x + G u would drop affine terms).
    const AttitudeModelJacobian jac = model_.jacobian(out_.x_hat, u, k);
    const Vec5 x_prior = out_.x_hat + Ts * model_.f(out_.x_hat, u, k);
    const Mat5 Phi = Mat5::Identity() + jac.F * Ts;
    Mat53 G = Mat53::Zero();
    G.bottomRows<3>() = jac.Gu.bottomRows<3>() * Ts;  // G = [0; M_CA] Ts
    const Mat5 P_prior = propagateCovariance(P_, Phi, G, Qu_, Qx_);
    const KalmanUpdate upd = kalmanUpdate(x_prior, P_prior, y, R_, config_.joseph_form);
    out_.x_hat = upd.x;
    P_ = upd.P;
    out_.innovation = upd.innovation;
    out_.nis = upd.nis;
  }
  out_.P_diag = P_.diagonal();
  prev_ = meas;
  return out_;
}

}  // namespace fcs
