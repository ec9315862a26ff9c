#pragma once
// Extended Kalman filter on x_F = [alpha beta p q r], H = I (spec: "EKF"), or,
// with EkfConfig::augment = kBias, the filter with model-error and bias states
// (bias_ekf.hpp) behind the same interface.
#include "fcs/core/bias_ekf.hpp"
#include "fcs/core/ekf_config.hpp"

namespace fcs {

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
  /// The measurement of the period predict() already predicted (it came late, realtime):
  /// the update alone, so predict() then correct(m) is step(m) exactly.
  const EkfOutput& correct(const SensorSample& measurement);

  /// Channels of x_F (bit i) the updates leave out (augment = kBias; the 5-state filter ignores it).
  void setIsolated(std::uint8_t mask) { bias_.setIsolated(mask); }

  const EkfOutput& output() const { return out_; }
  /// Covariance of x_F (augmented: its block of the full covariance).
  const Mat5& covariance() const { return P_; }
  const AttitudeModel& model() const { return model_; }
  const BiasEkf& bias() const { return bias_; }
  const EkfConfig& config() const { return config_; }

 private:
  EkfConfig config_;
  AttitudeModel model_;
  Mat5 R_, Qx_;
  Mat3 Qu_;
  Mat5 P_ = Mat5::Zero();
  /// x, P one sample ahead of the last, with the last measurement's inputs.
  void propagate();
  const EkfOutput& measure(const SensorSample& measurement, bool propagate_first);
  /// augment = kBias: the augmented filter does the work; out_ and P_ mirror it.
  const EkfOutput& fromBias(const EkfOutput& out);
  BiasEkf bias_;

  SensorSample prev_;
  EkfOutput out_;
  int outliers_in_row_ = 0;
};

}  // namespace fcs
