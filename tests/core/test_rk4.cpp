// RK4: fourth-order global convergence, on a known solution and on the plant.
#include <gtest/gtest.h>

#include <cmath>

#include "fcs/core/plant.hpp"
#include "fcs/core/rk4.hpp"
#include "fcs/core/trim.hpp"

namespace fcs {
namespace {

// Damped linear oscillator x'' + 2 z w x' + w^2 x = 0, x(0) = 1, x'(0) = 0.
constexpr double kW = 2.0, kZ = 0.1;

Eigen::Vector2d oscillatorExact(double t) {
  const double wd = kW * std::sqrt(1.0 - kZ * kZ), s = kZ * kW;
  const double e = std::exp(-s * t);
  const double x = e * (std::cos(wd * t) + s / wd * std::sin(wd * t));
  const double v = -e * (kW * kW / wd) * std::sin(wd * t);
  return {x, v};
}

double oscillatorError(double h, double T) {
  Eigen::Vector2d x(1.0, 0.0);
  const int n = static_cast<int>(std::lround(T / h));
  for (int i = 0; i < n; ++i)
    x = rk4Step(x, h, [](const Eigen::Vector2d& s) {
      return Eigen::Vector2d(s[1], -kW * kW * s[0] - 2.0 * kZ * kW * s[1]);
    });
  return (x - oscillatorExact(T)).norm();
}

TEST(Rk4, HalvingStepDividesOscillatorErrorBySixteen) {
  // GIVEN a linear oscillator with a known solution WHEN integrating 10 s with h = 0.1 and h = 0.05
  const double e1 = oscillatorError(0.1, 10.0), e2 = oscillatorError(0.05, 10.0);
  // THEN the global error shrinks by ~2^4
  EXPECT_GT(e1, 1e-9);  // well above round-off, so the ratio means something
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
}

TEST(Rk4, ExactForCubicPolynomialInTime) {
  // GIVEN x' = t^3 written as an autonomous system WHEN taking one RK4 step THEN it is exact (order 4)
  Eigen::Vector2d s(0.0, 0.5);  // [x, t]
  const double h = 0.3;
  s = rk4Step(s, h, [](const Eigen::Vector2d& z) { return Eigen::Vector2d(z[1] * z[1] * z[1], 1.0); });
  const double t0 = 0.5, t1 = 0.8;
  EXPECT_NEAR(s[0], (std::pow(t1, 4) - std::pow(t0, 4)) / 4.0, 1e-15);
  EXPECT_NEAR(s[1], t1, 1e-15);
}

// The plant from an off-trim state, servos moving but neither rate nor position limited, and every
// surface kept away from 0 so the |delta| drag terms stay smooth.
struct PlantRun {
  PlantConfig cfg;
  PlantState x0;
  double thrust_N;
  Vec3 cmd;
};

PlantRun plantRun() {
  PlantRun r;
  const TrimResult t = trimLevel(Airframe(r.cfg.airframe, r.cfg.scale), TrimCondition{22.0, 100.0});
  r.x0 = trimPlantState(t, r.cfg.actuator);
  r.x0[rb::kP] = 0.3;
  r.x0[rb::kQ] = -0.1;
  r.x0[rb::kR] = 0.05;
  r.x0[rb::kV] = 1.0;
  r.x0.segment<3>(12) = Vec3(deg2rad(2.0), r.x0[12 + surf::kElevator], deg2rad(-2.0));
  r.thrust_N = t.thrust_N;
  r.cmd = r.x0.segment<3>(12) + Vec3(deg2rad(1.0), deg2rad(-1.0), deg2rad(-1.0));
  return r;
}

PlantState runPlant(const PlantRun& r, double Ts, int substeps, double T) {
  PlantConfig cfg = r.cfg;
  cfg.Ts_s = Ts;
  cfg.substeps = substeps;
  Plant plant(cfg, r.x0, r.thrust_N);
  const int n = static_cast<int>(std::lround(T / Ts));
  for (int k = 0; k < n; ++k) plant.step(r.cmd);
  return plant.state();
}

TEST(Rk4, HalvingStepDividesPlantErrorBySixteen) {
  // GIVEN the plant's own derivative (6-DOF + servos) and a very fine-step reference (h = 0.01 ms)
  const PlantRun r = plantRun();
  const double T = 1.0;
  const PlantState ref = runPlant(r, 0.004, 400, T);
  // WHEN integrating with h = 4 ms and h = 2 ms
  const double e1 = (runPlant(r, 0.004, 1, T) - ref).cwiseAbs().maxCoeff();
  const double e2 = (runPlant(r, 0.002, 1, T) - ref).cwiseAbs().maxCoeff();
  // THEN the global error shrinks by ~2^4
  EXPECT_GT(e2, 1e-11);  // both well above the reference's own error and round-off
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
}

TEST(Rk4, PlantSubstepsEqualShorterSamples) {
  // GIVEN the same run WHEN integrating with Ts = 4 ms, 2 substeps and with Ts = 2 ms, no substeps
  // THEN the states agree (sub-stepping holds the command over the sample, exactly like shorter samples)
  const PlantRun r = plantRun();
  const PlantState a = runPlant(r, 0.004, 2, 0.4);
  const PlantState b = runPlant(r, 0.002, 1, 0.4);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace fcs
