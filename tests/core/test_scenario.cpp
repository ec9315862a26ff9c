// Reference scenarios.
#include <gtest/gtest.h>

#include <stdexcept>

#include "fcs/core/scenario.hpp"

namespace fcs {
namespace {

void expectReference(const ScenarioConfig& s, double alpha_trim, double t, double phi_deg, double dalpha_deg,
                     double beta_deg) {
  const Vec3 r = referenceAt(s, alpha_trim, t);
  EXPECT_NEAR(r[att::kPhi], deg2rad(phi_deg), 1e-12) << "phi at t = " << t;
  EXPECT_NEAR(r[att::kAlpha], alpha_trim + deg2rad(dalpha_deg), 1e-12) << "alpha at t = " << t;
  EXPECT_NEAR(r[att::kBeta], deg2rad(beta_deg), 1e-12) << "beta at t = " << t;
}

TEST(Scenario, PaperScenarioReferenceBeforeAndAfterEachStep) {
  // GIVEN the paper scenario and a trim alpha
  const ScenarioConfig s = paperScenario();
  const double a = deg2rad(3.7);
  // THEN phi_r: 0 -> +20 deg at 5 s, -> -20 deg at 40 s; alpha_r: trim, +2 at 28 s, -2 at 30 s, trim at 32 s; beta_r 0
  expectReference(s, a, 0.0, 0.0, 0.0, 0.0);
  expectReference(s, a, 4.995, 0.0, 0.0, 0.0);
  expectReference(s, a, 5.0, 20.0, 0.0, 0.0);
  expectReference(s, a, 5.005, 20.0, 0.0, 0.0);
  expectReference(s, a, 27.995, 20.0, 0.0, 0.0);
  expectReference(s, a, 28.0, 20.0, 2.0, 0.0);
  expectReference(s, a, 29.995, 20.0, 2.0, 0.0);
  expectReference(s, a, 30.0, 20.0, -2.0, 0.0);
  expectReference(s, a, 31.995, 20.0, -2.0, 0.0);
  expectReference(s, a, 32.0, 20.0, 0.0, 0.0);
  expectReference(s, a, 39.995, 20.0, 0.0, 0.0);
  expectReference(s, a, 40.0, -20.0, 0.0, 0.0);
  expectReference(s, a, 59.995, -20.0, 0.0, 0.0);
  // and the scenario is 60 s from the 22 m/s, 100 m trim
  EXPECT_EQ(s.duration_s, 60.0);
  EXPECT_EQ(s.trim.V_mps, 22.0);
  EXPECT_EQ(s.trim.h_m, 100.0);
}

TEST(Scenario, StepTimeComputedAsSampleCountStillSwitches) {
  // GIVEN t = k Ts with accumulated rounding (1000 * 0.005) THEN the 5 s step is already active
  const ScenarioConfig s = paperScenario();
  double t = 0.0;
  for (int k = 0; k < 1000; ++k) t += 0.005;
  EXPECT_NEAR(referenceAt(s, 0.0, t)[att::kPhi], deg2rad(20.0), 1e-12);
}

TEST(Scenario, StepAndDoubletScenarios) {
  const ScenarioConfig st = stepScenario(att::kBeta, 2.0, deg2rad(5.0), 10.0);
  EXPECT_EQ(st.duration_s, 10.0);
  expectReference(st, 0.05, 1.995, 0.0, 0.0, 0.0);
  expectReference(st, 0.05, 2.0, 0.0, 0.0, 5.0);
  const ScenarioConfig d = doubletScenario(att::kAlpha, 1.0, deg2rad(3.0), 0.5, 4.0);
  expectReference(d, 0.05, 0.995, 0.0, 0.0, 0.0);
  expectReference(d, 0.05, 1.0, 0.0, 3.0, 0.0);
  expectReference(d, 0.05, 1.5, 0.0, -3.0, 0.0);
  expectReference(d, 0.05, 2.0, 0.0, 0.0, 0.0);
}

TEST(Scenario, RejectsTooManyStepsAndBadChannel) {
  ScenarioConfig s;
  EXPECT_THROW(s.addStep(1.0, 3, 0.1), std::invalid_argument);
  EXPECT_THROW(s.addStep(1.0, -1, 0.1), std::invalid_argument);
  for (int i = 0; i < ScenarioConfig::kMaxSteps; ++i) s.addStep(i, att::kPhi, 0.01);
  EXPECT_THROW(s.addStep(99.0, att::kPhi, 0.01), std::length_error);
  EXPECT_EQ(s.n_steps, ScenarioConfig::kMaxSteps);
}

}  // namespace
}  // namespace fcs
