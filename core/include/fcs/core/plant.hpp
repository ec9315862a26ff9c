#pragma once
// The simulated plant: 6-DOF rigid body (the "actual", uncertain airframe) plus
// three servos, integrated together with RK4 at the sample period.
#include <cstdint>

#include "fcs/core/actuator.hpp"
#include "fcs/core/rigid_body.hpp"

namespace fcs {

struct PlantConfig {
  AirframeConfig airframe;
  AeroScale scale = AeroScale::uniform(0.3);  ///< actual = (1+F) nominal, F = +0.3
  ActuatorConfig actuator;
  AttitudeDisturbance disturbance{Vec3::Constant(0.03)};  ///< d1 = 30 mrad/s on phi, alpha, beta dot
  double Ts_s = 0.005;
  int substeps = 1;  ///< RK4 sub-steps per sample, command held over the sample
};

/// Joint state: [rigid body (12); servo position d (3); servo rate state v (3)].
using PlantState = Eigen::Matrix<double, 18, 1>;

/// What the plant knows of itself at one sample.
struct PlantTruth {
  std::int64_t step = 0;
  double t_s = 0.0;
  Vec12 x = Vec12::Zero();         ///< rigid-body states (rb::Index)
  Vec3 servo_rad = Vec3::Zero();    ///< servo positions d (what the position sensor reads)
  Vec3 surface_rad = Vec3::Zero();  ///< actual deflections d + bias
  Vec3 servo_rate_radps = Vec3::Zero();  ///< d_dot = sat_rate(v)
  double V_mps = 0.0, alpha_rad = 0.0, beta_rad = 0.0;
  double thrust_N = 0.0;
};

class Plant {
 public:
  Plant(const PlantConfig& config, const PlantState& initial, double thrust_N);

  /// Integrates one sample with the command held; returns the truth at the new sample.
  const PlantTruth& step(const Vec3& delta_cmd_rad);
  const PlantTruth& truth() const { return truth_; }
  const PlantState& state() const { return x_; }
  const Airframe& airframe() const { return airframe_; }
  const PlantConfig& config() const { return config_; }

  /// d/dt of the joint state (exposed for tests and linearisation).
  PlantState derivative(const PlantState& x, const Vec3& delta_cmd_rad) const;

 private:
  void updateTruth();

  PlantConfig config_;
  Airframe airframe_;
  double thrust_N_;
  PlantState x_;
  std::int64_t k_ = 0;
  PlantTruth truth_;
};

}  // namespace fcs
