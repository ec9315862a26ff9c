#include "fcs/core/plant.hpp"

#include "fcs/core/rk4.hpp"

namespace fcs {

Plant::Plant(const PlantConfig& config, const PlantState& initial, double thrust_N)
    : config_(config), airframe_(config.airframe, config.scale), thrust_N_(thrust_N), x_(initial) {
  updateTruth();
}

PlantState Plant::derivative(const PlantState& x, const Vec3& delta_cmd) const {
  PlantState dx;
  const Eigen::Matrix<double, 6, 1> servo = x.tail<6>();
  const Vec3 surface = servo.head<3>() + Vec3::Constant(config_.actuator.bias_rad);
  dx.head<12>() = rigidBodyDerivative(airframe_, x.head<12>(), surface, thrust_N_, config_.disturbance);
  dx.tail<6>() = actuatorDerivative(config_.actuator, servo, delta_cmd);
  return dx;
}

const PlantTruth& Plant::step(const Vec3& delta_cmd) {
  const double h = config_.Ts_s / config_.substeps;
  for (int i = 0; i < config_.substeps; ++i) {
    x_ = rk4Step(x_, h, [&](const PlantState& s) { return derivative(s, delta_cmd); });
    Eigen::Matrix<double, 6, 1> servo = x_.tail<6>();
    applyPositionStop(config_.actuator, servo);
    x_.tail<6>() = servo;
  }
  ++k_;
  updateTruth();
  return truth_;
}

void Plant::updateTruth() {
  truth_.step = k_;
  truth_.t_s = static_cast<double>(k_) * config_.Ts_s;
  truth_.x = x_.head<12>();
  truth_.servo_rad = x_.segment<3>(12);
  truth_.surface_rad = truth_.servo_rad + Vec3::Constant(config_.actuator.bias_rad);
  const double rate_limit = config_.actuator.rate_limit_radps;
  truth_.servo_rate_radps = x_.segment<3>(15).cwiseMax(-rate_limit).cwiseMin(rate_limit);
  const AirData air = airData(truth_.x.segment<3>(rb::kU));
  truth_.V_mps = air.V_mps;
  truth_.alpha_rad = air.alpha_rad;
  truth_.beta_rad = air.beta_rad;
  truth_.thrust_N = thrust_N_;
}

}  // namespace fcs
