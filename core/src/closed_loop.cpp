#include "fcs/core/closed_loop.hpp"

#include <cmath>
#include <stdexcept>

namespace fcs {

TrimResult trimActualPlant(const PlantConfig& plant, const TrimCondition& condition) {
  const TrimResult t = trimLevel(Airframe(plant.airframe, plant.scale), condition);
  if (!t.converged) throw std::runtime_error("ClosedLoop: trim did not converge");
  return t;
}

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
      ekf_(config.ekf, config.plant.airframe, config.validation, config.failsafe.fdi),
      controller_(config.controller, config.plant.airframe, config.feed == ControllerFeed::kEkf,
                  nominalTrimSurfaces(config), config.validation, config.failsafe),
      surfaces_(config.plant.Ts_s, plant_.truth().servo_rad, config.validation, config.failsafe) {}

Vec3 nominalTrimSurfaces(const ClosedLoopConfig& config) {
  return trimLevel(Airframe(config.plant.airframe), config.scenario.trim).surface_rad;
}

std::int64_t scenarioSteps(const ClosedLoopConfig& c) {
  return static_cast<std::int64_t>(std::llround(c.scenario.duration_s / c.plant.Ts_s));
}

std::int64_t ClosedLoop::totalSteps() const { return scenarioSteps(config_); }

const ClosedLoopSample& ClosedLoop::step() {
  sample_.truth = plant_.truth();
  sample_.clean = measureClean(sample_.truth);
  sample_.measured = noise_.step(sample_.clean);
  const double t = sample_.truth.t_s;  // every consumer's clock: sample time
  sample_.estimate = ekf_.step(&sample_.measured);
  sample_.rejected = ekf_.lastVerdict().ok() ? 0 : 1;
  sample_.y_r = referenceAt(config_.scenario, trim_.alpha_rad, t);
  SupervisorInput in;
  in.now_s = t;
  in.measurement = &sample_.measured;
  in.estimate = &sample_.estimate;
  in.estimate_t_s = sample_.measured.t_s;
  in.reference = &sample_.y_r;
  in.reference_t_s = t;
  const SupervisorOutput& c = controller_.step(in);
  sample_.rejected += c.rejected;
  sample_.mode = c.mode;
  sample_.isolated = c.isolated;
  sample_.isolation_cause = c.isolation_cause;
  sample_.delta_cmd = c.delta_cmd;
  if (c.control) {
    sample_.controller_input = controller_.lastInput();
    sample_.control = *c.control;
  }
  const SurfaceFailsafeOutput& u = surfaces_.step(t, &sample_.delta_cmd);
  sample_.rejected += u.rejection.ok() ? 0 : 1;
  sample_.surfaces = u.state;
  sample_.delta_applied = u.delta_cmd;
  plant_.step(u.delta_cmd);
  ++k_;
  return sample_;
}

}  // namespace fcs
