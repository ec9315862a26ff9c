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
  /// Chi-square gate on the NIS (5 degrees of freedom): a measurement above it is an
  /// outlier, not used (predict only) and counted. 30 ~ P(chi2_5 > 30) = 1.5e-5.
  double nis_gate = 30.0;
  /// After this many outliers in a row the filter, not the sensor, is taken to be
  /// wrong: it restarts from the measurement (x = y, P = R).
  int nis_reset_after = 20;
  /// Without a measurement the filter predicts for this long, then holds x and
  /// reports invalid; the next measurement restarts it.
  double max_predict_s = 0.05;
};

struct EkfOutput {
  Vec5 x_hat = Vec5::Zero();       ///< [alpha beta p q r] (rad, rad/s)
  Vec5 P_diag = Vec5::Zero();      ///< diagonal of the posterior covariance
  Vec5 innovation = Vec5::Zero();  ///< y - x_hat_prior
  double nis = 0.0;                ///< innovation' S^-1 innovation
  bool valid = false;              ///< false until the first measurement, and after max_predict_s without one
  bool updated = false;            ///< this output used a measurement (false: predicted only)
  bool outlier = false;            ///< this measurement failed the NIS gate
  std::uint64_t outliers = 0;      ///< measurements rejected by the NIS gate so far
  double since_update_s = 0.0;     ///< time since the last measurement update
};

class Ekf {
 public:
  Ekf(const EkfConfig& config, const AirframeConfig& nominal);

  /// Predicts from the previous sample with that sample's known inputs and
  /// servo positions u_m, then updates with this measurement unless its NIS
  /// fails the gate. The first call (and the first after the filter went
  /// invalid) initialises x_hat = y, P = R.
  const EkfOutput& step(const SensorSample& measurement);
  /// A sample period without a (usable) measurement: predicts with the last
  /// inputs, the covariance grows; after max_predict_s, x is held and invalid.
  const EkfOutput& predict();

  const EkfOutput& output() const { return out_; }
  const Mat5& covariance() const { return P_; }
  const AttitudeModel& model() const { return model_; }

 private:
  EkfConfig config_;
  AttitudeModel model_;
  Mat5 R_, Qx_;
  Mat3 Qu_;
  Mat5 P_ = Mat5::Zero();
  /// x, P one sample ahead of the last, with the last measurement's inputs.
  void propagate();

  SensorSample prev_;
  EkfOutput out_;
  int outliers_in_row_ = 0;
};

}  // namespace fcs
