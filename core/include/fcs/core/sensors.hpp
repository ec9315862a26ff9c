#pragma once
// Sensor model (what a clean sensor suite reads from the plant) and the noise
// injector (spec: "Sensors and noise injector").
#include <array>
#include <cstdint>

#include "fcs/core/plant.hpp"
#include "fcs/core/random.hpp"
#include "fcs/core/sensor_faults.hpp"

namespace fcs {

/// Channels of a sensor sample, in the order of SensorSample::values().
namespace ch {
enum Index : int {
  kAlpha = 0, kBeta, kP, kQ, kR,   // x_F, the estimator's measurement y
  kPhi, kTheta, kPsi,              // Euler angles (rad)
  kV, kH,                          // airspeed (m/s), altitude (m)
  kServoA, kServoE, kServoR,       // servo positions u_m (rad)
  kCount
};
}
using SensorVector = Eigen::Matrix<double, ch::kCount, 1>;

/// One sample of the sensor suite. `thrust_N` is the known engine thrust
/// (from the throttle setting); it is not corrupted by the injector.
struct SensorSample {
  std::int64_t step = 0;         ///< the period it is delivered in: its consumers compute each step once
  double t_s = 0.0;              ///< time the sample was taken
  SensorVector y = SensorVector::Zero();
  double thrust_N = 0.0;

  Vec5 xF() const { return y.head<5>(); }
  Vec3 euler() const { return y.segment<3>(ch::kPhi); }
  Vec3 servo() const { return y.segment<3>(ch::kServoA); }
  double V() const { return y[ch::kV]; }
};

/// Clean reading of the plant's truth (no noise, no delay).
SensorSample measureClean(const PlantTruth& truth);

struct NoiseConfig {
  double switch_on_s = 12.0;  ///< noise and bias are applied from this time on
  /// Standard deviation per channel (rad, rad/s, m/s, m); spec: 2 deg alpha/beta, 5 deg/s p q r.
  SensorVector sigma = (SensorVector() << deg2rad(2), deg2rad(2), deg2rad(5), deg2rad(5), deg2rad(5),
                        0, 0, 0, 0, 0, 0, 0, 0).finished();
  /// Mean bias per channel; spec: +0.2 (deg, deg/s) on alpha beta p q r.
  SensorVector bias = (SensorVector() << deg2rad(0.2), deg2rad(0.2), deg2rad(0.2), deg2rad(0.2), deg2rad(0.2),
                       0, 0, 0, 0, 0, 0, 0, 0).finished();
  int delay_samples = 1;  ///< every measurement reaches its consumer this many samples late
  std::uint64_t seed = 1;
  FaultTable faults;  ///< fault modes from the start (sensor_faults.hpp); switchable while running
};

/// Delays, adds Gaussian noise and bias from the switch-on time, then applies
/// the fault modes (sensor_faults.hpp). Deterministic
/// for a seed: one normal deviate is drawn per channel per sample whether or
/// not noise is on yet, so every run with a seed sees the same sequence.
class NoiseInjector {
 public:
  static constexpr int kMaxDelay = 64;
  explicit NoiseInjector(const NoiseConfig& config);

  /// Takes the clean sample of step k, returns the measurement delivered at step k
  /// (the clean sample of step k - delay, corrupted). The header (step, t_s)
  /// keeps the stamp of the underlying measurement.
  SensorSample step(const SensorSample& clean);

  const NoiseConfig& config() const { return config_; }
  /// The fault modes, switchable between steps (the noise node's control topic).
  SensorFaults& faults() { return faults_; }
  const SensorFaults& faults() const { return faults_; }
  /// Extra delay a fault may still add (the line's room beyond delay_samples).
  int maxFaultDelay() const { return kMaxDelay - config_.delay_samples; }

 private:
  NoiseConfig config_;
  Rng rng_;
  SensorFaults faults_;
  std::array<SensorSample, kMaxDelay + 1> line_{};
  std::int64_t count_ = 0;
};

}  // namespace fcs
