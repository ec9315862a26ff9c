#include "fcs/core/closed_loop.hpp"

#include <cmath>
#include <stdexcept>

namespace fcs {
namespace {

TrimResult trimActualPlant(const PlantConfig& plant, const TrimCondition& condition) {
  const TrimResult t = trimLevel(Airframe(plant.airframe, plant.scale), condition);
  if (!t.converged) throw std::runtime_error("ClosedLoop: trim did not converge");
  return t;
}

}  // namespace

DtibsInput controllerInput(const SensorSample& m, const EkfOutput& est, ControllerFeed feed, const Vec3& y_r) {
  DtibsInput in;
  const Vec5 xF = feed == ControllerFeed::kEkf ? est.x_hat : m.xF();
  in.x1 = Vec3(m.y[ch::kPhi], xF[xf::kAlpha], xF[xf::kBeta]);
  in.x2 = xF.tail<3>();
  in.u_m = m.servo();
  in.y_r = y_r;
  in.known = {m.V(), m.y[ch::kPhi], m.y[ch::kTheta], m.thrust_N};
  return in;
}

ClosedLoop::ClosedLoop(const ClosedLoopConfig& config)
    : config_(config),
      trim_(trimActualPlant(config.plant, config.scenario.trim)),
      plant_(config.plant, trimPlantState(trim_, config.plant.actuator), trim_.thrust_N),
      noise_(config.noise),
      ekf_(config.ekf, config.plant.airframe),
      controller_(config.controller, config.plant.airframe) {}

std::int64_t scenarioSteps(const ClosedLoopConfig& c) {
  return static_cast<std::int64_t>(std::llround(c.scenario.duration_s / c.plant.Ts_s));
}

std::int64_t ClosedLoop::totalSteps() const { return scenarioSteps(config_); }

const ClosedLoopSample& ClosedLoop::step() {
  sample_.truth = plant_.truth();
  sample_.clean = measureClean(sample_.truth);
  sample_.measured = noise_.step(sample_.clean);
  sample_.estimate = ekf_.step(sample_.measured);
  sample_.y_r = referenceAt(config_.scenario, trim_.alpha_rad, sample_.truth.t_s);
  sample_.controller_input = controllerInput(sample_.measured, sample_.estimate, config_.feed, sample_.y_r);
  sample_.control = controller_.step(sample_.controller_input);
  plant_.step(sample_.control.delta_cmd);
  ++k_;
  return sample_;
}

}  // namespace fcs
