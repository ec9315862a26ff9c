// Servo model: second order, rate and position limited, surface = servo + bias.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fcs/core/actuator.hpp"
#include "fcs/core/plant.hpp"
#include "fcs/core/rk4.hpp"
#include "fcs/core/trim.hpp"

namespace fcs {
namespace {

using Servo6 = Eigen::Matrix<double, 6, 1>;

// A plant starting in (bias-corrected) trim at 22 m/s, the default configuration.
Plant trimmedPlant(PlantConfig cfg = {}) {
  const TrimResult t = trimLevel(Airframe(cfg.airframe, cfg.scale), TrimCondition{22.0, 100.0});
  return Plant(cfg, trimPlantState(t, cfg.actuator), t.thrust_N);
}

TEST(Actuator, SmallStepOvershootMatchesDampingRatio) {
  // GIVEN the servo at rest at 0 and a 1 deg step (peak rate ~44 deg/s: linear regime)
  const ActuatorConfig cfg;
  const double step = deg2rad(1.0);
  Servo6 s = Servo6::Zero();
  const Vec3 cmd = Vec3::Constant(step);
  // WHEN integrated with a fine step (0.05 ms, so neither sampling nor RK4 error matters)
  double peak = 0.0;
  const double h = 5e-5;
  for (int i = 0; i < 10000; ++i) {  // 0.5 s
    s = rk4Step(s, h, [&](const Servo6& z) { return actuatorDerivative(cfg, z, cmd); });
    peak = std::max(peak, s[surf::kElevator]);
  }
  // THEN the overshoot is exp(-pi zeta / sqrt(1 - zeta^2)) = 2.84 % for zeta = 0.75, within 0.2 percentage points
  const double expected_pct = 100.0 * std::exp(-kPi * 0.75 / std::sqrt(1.0 - 0.75 * 0.75));
  EXPECT_NEAR(expected_pct, 2.84, 0.005);
  EXPECT_NEAR(100.0 * (peak - step) / step, expected_pct, 0.2);
  // and the servo settles on the command
  EXPECT_NEAR(s[surf::kElevator], step, 1e-9);
}

TEST(Actuator, PlantServoOvershootAtSampleRateMatchesDampingRatio) {
  // GIVEN the plant's servos in trim WHEN every surface gets a +1 deg step at the shipped 5 ms sample rate
  Plant plant = trimmedPlant();
  const Vec3 d0 = plant.truth().servo_rad;
  const double step = deg2rad(1.0);
  Vec3 peak = d0;
  for (int k = 0; k < 60; ++k) peak = peak.cwiseMax(plant.step(d0 + Vec3::Constant(step)).servo_rad);
  // THEN the sampled peak overshoot is still 2.84 % within 0.2 percentage points
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(100.0 * (peak[i] - d0[i] - step) / step, 2.84, 0.2) << "surface " << i;
}

TEST(Actuator, LargeStepNeverExceedsRateLimit) {
  // GIVEN the plant in trim WHEN each servo is commanded 20 deg away (a rate-limited move)
  Plant plant = trimmedPlant();
  const double limit = deg2rad(120.0);
  const double Ts = plant.config().Ts_s;
  const Vec3 d0 = plant.truth().servo_rad;
  const Vec3 cmd = d0 + Vec3(deg2rad(20.0), -deg2rad(20.0), deg2rad(20.0));
  double max_rate = 0.0, max_fd_rate = 0.0;
  Vec3 prev = d0;
  for (int k = 0; k < 100; ++k) {
    const PlantTruth& t = plant.step(cmd);
    // THEN neither the reported servo rate nor the position's finite difference exceeds 120 deg/s
    max_rate = std::max(max_rate, t.servo_rate_radps.cwiseAbs().maxCoeff());
    max_fd_rate = std::max(max_fd_rate, ((t.servo_rad - prev) / Ts).cwiseAbs().maxCoeff());
    prev = t.servo_rad;
  }
  EXPECT_LE(max_rate, limit);
  EXPECT_LE(max_fd_rate, limit * (1.0 + 1e-12));
  // and the move really was rate limited (the check is not vacuous)
  EXPECT_GT(max_fd_rate, 0.99 * limit);
  EXPECT_NEAR(plant.truth().servo_rad[surf::kAileron], cmd[surf::kAileron], deg2rad(0.05));
}

TEST(Actuator, FortyDegreeCommandNeverTakesServoPastPositionLimit) {
  // GIVEN the plant in trim WHEN commanded +40 deg on aileron, -40 deg on elevator, +40 deg on rudder
  Plant plant = trimmedPlant();
  const double limit = deg2rad(25.0);
  const Vec3 cmd(deg2rad(40.0), -deg2rad(40.0), deg2rad(40.0));
  double max_abs = 0.0;
  for (int k = 0; k < 100; ++k) max_abs = std::max(max_abs, plant.step(cmd).servo_rad.cwiseAbs().maxCoeff());
  // THEN no servo goes past 25 deg, but they do reach it
  EXPECT_LE(max_abs, limit);
  EXPECT_NEAR(max_abs, limit, 1e-12);
  EXPECT_NEAR(plant.truth().servo_rad[surf::kElevator], -limit, 1e-9);
}

TEST(Actuator, PositionStopHaltsMotionIntoTheStopButNotAwayFromIt) {
  // GIVEN servos pushed past their 25 deg stops: aileron and rudder still moving outward, elevator
  // already moving back inward
  const ActuatorConfig c;
  const double lim = c.position_limit_rad;
  Servo6 dv;
  dv << lim + 0.01, -lim - 0.02, lim + 0.03, deg2rad(50.0), deg2rad(30.0), -deg2rad(20.0);
  // WHEN the mechanical stop acts
  applyPositionStop(c, dv);
  // THEN each sits on its stop; motion into the stop is halted, motion away from it is kept
  EXPECT_EQ(dv[0], lim);
  EXPECT_EQ(dv[1], -lim);
  EXPECT_EQ(dv[2], lim);
  EXPECT_EQ(dv[3], 0.0);             // +50 deg/s into the + stop: halted
  EXPECT_EQ(dv[4], deg2rad(30.0));   // +30 deg/s away from the - stop: kept
  EXPECT_EQ(dv[5], -deg2rad(20.0));  // -20 deg/s away from the + stop: kept
  // and a servo inside its range is not touched
  Servo6 inside;
  inside << 0.1, -0.2, 0.0, 1.0, -1.0, 0.5;
  const Servo6 before = inside;
  applyPositionStop(c, inside);
  EXPECT_EQ(inside, before);
}

TEST(Actuator, SurfaceIsServoPlusBias) {
  // GIVEN the plant with its +0.3 deg bias WHEN moving the servos
  Plant plant = trimmedPlant();
  const double bias = deg2rad(0.3);
  for (int k = 0; k < 50; ++k) {
    const PlantTruth& t = plant.step(Vec3(deg2rad(5.0), deg2rad(-3.0), deg2rad(2.0)));
    // THEN every surface deflection is the servo position plus 0.3 deg
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(t.surface_rad[i] - t.servo_rad[i], bias, 1e-15);
  }
}

TEST(Actuator, RigidBodySeesServoPlusBias) {
  // GIVEN a plant state WHEN evaluating the plant derivative
  Plant plant = trimmedPlant();
  PlantState x = plant.state();
  x.segment<3>(12) += Vec3(deg2rad(2.0), deg2rad(-1.0), deg2rad(0.5));
  const Vec3 cmd(0.01, -0.02, 0.03);
  const PlantState dx = plant.derivative(x, cmd);
  // THEN the rigid body is driven by servo + bias, the servos by the command
  const Vec3 surface = x.segment<3>(12) + Vec3::Constant(deg2rad(0.3));
  const Vec12 expected = rigidBodyDerivative(plant.airframe(), x.head<12>(), surface, plant.truth().thrust_N,
                                             plant.config().disturbance);
  EXPECT_LT((dx.head<12>() - expected).cwiseAbs().maxCoeff(), 1e-12);
  const Servo6 servo = x.tail<6>();
  EXPECT_LT((dx.tail<6>() - actuatorDerivative(plant.config().actuator, servo, cmd)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Actuator, TrimmedPlantWithBiasStartsInEquilibrium) {
  // GIVEN the plant trimmed with the servos 0.3 deg short of the trimmed surfaces and no disturbance
  PlantConfig cfg;
  cfg.disturbance.d1_radps.setZero();
  Plant plant = trimmedPlant(cfg);
  const Vec3 servo0 = plant.truth().servo_rad;
  // WHEN commanding the servo positions it starts at
  const PlantState dx = plant.derivative(plant.state(), servo0);
  // THEN nothing moves except the position along the flight path
  EXPECT_LT(dx.segment<9>(rb::kU).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(dx.tail<6>().cwiseAbs().maxCoeff(), 1e-12);
  for (int k = 0; k < 200; ++k) plant.step(servo0);
  EXPECT_NEAR(plant.truth().V_mps, 22.0, 1e-6);
  EXPECT_LT(plant.truth().x.segment<3>(rb::kP).cwiseAbs().maxCoeff(), 1e-7);
}

}  // namespace
}  // namespace fcs
