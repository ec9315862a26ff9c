#pragma once
// The EKF augmented with model-error and sensor-bias states (issue 15,
// docs/estimation.md): the model of bias_model.hpp, measured by the five noisy
// channels and the noise-free phi theta psi h. Same life cycle as the 5-state
// filter (ekf.hpp): initialise from the first measurement, NIS gate, restart
// after a run of outliers, predict-only without measurements.
#include "fcs/core/bias_model.hpp"
#include "fcs/core/ekf_config.hpp"
#include "fcs/core/sensors.hpp"

namespace fcs {

class BiasEkf {
 public:
  BiasEkf(const EkfConfig& config, const AirframeConfig& nominal);

  const EkfOutput& step(const SensorSample& measurement);
  const EkfOutput& predict();
  /// The late measurement of the period predict() predicted: the update alone (ekf.hpp).
  const EkfOutput& correct(const SensorSample& measurement);
  /// Channels of x_F (bit i: alpha beta p q r) left out of the updates: their H row and
  /// innovation are zeroed, so the kinematic relations and the model carry those states.
  void setIsolated(std::uint8_t mask) { isolated_ = mask; }

  const EkfOutput& output() const { return out_; }
  const VecB& state() const { return x_; }
  const MatB& covariance() const { return P_; }
  const BiasModel& model() const { return model_; }
  /// The covariance a (re)start begins with, and R of the measured channels.
  const MatB& initialCovariance() const { return P0_; }
  const MatBm& measurementCovariance() const { return R_; }
  const MatB& processNoise() const { return Q_; }

 private:
  void initialise(const SensorSample& measurement);
  void propagate();
  const EkfOutput& measure(const SensorSample& measurement, bool propagate_first);
  void publish();

  EkfConfig config_;
  BiasModel model_;
  MatB Q_;       ///< process noise per sample
  MatB P0_;      ///< covariance a (re)start begins with
  MatBm R_;
  MatBmB H_;
  Mat3 Qu_;
  VecB x_ = VecB::Zero();
  MatB P_ = MatB::Zero();
  SensorSample prev_;
  EkfOutput out_;
  int outliers_in_row_ = 0;
  std::uint8_t isolated_ = 0;
};

}  // namespace fcs
