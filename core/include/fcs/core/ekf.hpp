#pragma once
// Extended Kalman filter on x_F = [alpha beta p q r], H = I (spec: "EKF").
#include "fcs/core/attitude_model.hpp"
#include "fcs/core/sensors.hpp"

namespace fcs {

struct EkfConfig {
  double Ts_s = 0.005;
  /// Measurement noise sigma per state: R = diag(sigma^2). Spec: 2 deg, 2 deg, 5 deg/s x3.
  Vec5 sigma_meas = (Vec5() << deg2rad(2), deg2rad(2), deg2rad(5), deg2rad(5), deg2rad(5)).finished();
  double qx_factor = 0.02;               ///< Qx = qx_factor * R
  double qu_sigma_rad = deg2rad(0.3);    ///< Qu = qu_sigma^2 I (servo position uncertainty)
  bool joseph_form = true;               ///< covariance update in Joseph form
};

struct EkfOutput {
  Vec5 x_hat = Vec5::Zero();       ///< [alpha beta p q r] (rad, rad/s)
  Vec5 P_diag = Vec5::Zero();      ///< diagonal of the posterior covariance
  Vec5 innovation = Vec5::Zero();  ///< y - x_hat_prior
  double nis = 0.0;                ///< innovation' S^-1 innovation
  bool valid = false;              ///< false until the first measurement arrived
};

class Ekf {
 public:
  Ekf(const EkfConfig& config, const AirframeConfig& nominal);

  /// Predicts from the previous sample with that sample's known inputs and
  /// servo positions u_m, then updates with this measurement. The first call
  /// initialises x_hat = y, P = R.
  const EkfOutput& step(const SensorSample& measurement);

  const EkfOutput& output() const { return out_; }
  const Mat5& covariance() const { return P_; }
  const AttitudeModel& model() const { return model_; }

 private:
  EkfConfig config_;
  AttitudeModel model_;
  Mat5 R_, Qx_;
  Mat3 Qu_;
  Mat5 P_ = Mat5::Zero();
  SensorSample prev_;
  EkfOutput out_;
};

}  // namespace fcs
