#include "fcs/core/ekf.hpp"

#include "fcs/core/kalman.hpp"

namespace fcs {

Ekf::Ekf(const EkfConfig& config, const AirframeConfig& nominal)
    : config_(config), model_(nominal), bias_(config, nominal) {
  R_ = config.sigma_meas.cwiseAbs2().asDiagonal();
  Qx_ = config.qx_factor * R_;
  Qu_ = Mat3::Identity() * config.qu_sigma_rad * config.qu_sigma_rad;
}

void Ekf::propagate() {
  const double Ts = config_.Ts_s;
  const KnownInputs k{prev_.V(), prev_.euler()[0], prev_.euler()[1], prev_.thrust_N};
  const Vec3 u = prev_.servo();
  // Predict with the nonlinear model (spec: Phi x + G u would drop affine terms).
  const AttitudeModelJacobian jac = model_.jacobian(out_.x_hat, u, k);
  const Mat5 Phi = Mat5::Identity() + jac.F * Ts;
  Mat53 G = Mat53::Zero();
  G.bottomRows<3>() = jac.Gu.bottomRows<3>() * Ts;  // G = [0; M_CA] Ts
  out_.x_hat += Ts * model_.f(out_.x_hat, u, k);
  P_ = propagateCovariance(P_, Phi, G, Qu_, Qx_);
}

const EkfOutput& Ekf::fromBias(const EkfOutput& out) {
  out_ = out;
  P_ = bias_.covariance().topLeftCorner<5, 5>();
  return out_;
}

const EkfOutput& Ekf::step(const SensorSample& meas) {
  if (config_.augment == EkfAugment::kBias) return fromBias(bias_.step(meas));
  return measure(meas, true);
}

const EkfOutput& Ekf::correct(const SensorSample& meas) {
  if (config_.augment == EkfAugment::kBias) return fromBias(bias_.correct(meas));
  return measure(meas, false);
}

const EkfOutput& Ekf::measure(const SensorSample& meas, bool propagate_first) {
  const Vec5 y = meas.xF();
  out_.updated = true;
  out_.outlier = false;
  if (!out_.valid || outliers_in_row_ >= config_.nis_reset_after) {
    out_.x_hat = y;
    P_ = R_;
    out_.innovation.setZero();
    out_.nis = 0.0;
    out_.valid = true;
    outliers_in_row_ = 0;
  } else {
    if (propagate_first) propagate();
    const KalmanUpdate upd = kalmanUpdate(out_.x_hat, P_, y, R_, config_.joseph_form);
    out_.innovation = upd.innovation;
    out_.nis = upd.nis;
    if (upd.nis > config_.nis_gate) {  // an outlier: keep the prediction
      out_.updated = false;
      out_.outlier = true;
      ++out_.outliers;
      ++outliers_in_row_;
    } else {
      out_.x_hat = upd.x;
      P_ = upd.P;
      outliers_in_row_ = 0;
    }
  }
  // (correct: predict() counted this period already)
  out_.since_update_s = out_.updated ? 0.0 : out_.since_update_s + (propagate_first ? config_.Ts_s : 0.0);
  out_.P_diag = P_.diagonal();
  prev_ = meas;
  return out_;
}

const EkfOutput& Ekf::predict() {
  if (config_.augment == EkfAugment::kBias) return fromBias(bias_.predict());
  out_.updated = false;
  out_.outlier = false;
  if (!out_.valid) return out_;  // nothing to predict from yet, or already given up
  out_.since_update_s += config_.Ts_s;
  if (out_.since_update_s <= config_.max_predict_s + 1e-9) {
    propagate();
  } else {
    out_.valid = false;  // x held; the covariance keeps growing to say so
    P_ += Qx_;
  }
  out_.P_diag = P_.diagonal();
  return out_;
}

}  // namespace fcs
