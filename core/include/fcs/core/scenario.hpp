#pragma once
// Reference scenarios: the trim condition plus a list of steps on the
// reference y_r = [phi alpha beta] (spec: "The paper scenario").
#include <array>

#include "fcs/core/trim.hpp"

namespace fcs {

struct ReferenceStep {
  double t_s = 0.0;
  int channel = att::kPhi;   ///< att::Index
  double delta_rad = 0.0;    ///< change of the reference at t_s
};

struct ScenarioConfig {
  static constexpr int kMaxSteps = 32;
  double duration_s = 60.0;
  TrimCondition trim{22.0, 100.0};
  std::array<ReferenceStep, kMaxSteps> steps{};
  int n_steps = 0;

  void addStep(double t_s, int channel, double delta_rad);
};

/// The paper's scenario: phi_r 0 -> +20 deg at 5 s, +20 -> -20 deg at 40 s;
/// alpha_r +2 deg at 28 s, -2 deg (from trim) at 30 s, back at 32 s; beta_r = 0.
ScenarioConfig paperScenario();
/// A single step of `delta_rad` on one channel at t_s.
ScenarioConfig stepScenario(int channel, double t_s, double delta_rad, double duration_s);
/// A doublet: +amplitude at t_s, -amplitude at t_s + width, back at t_s + 2 width.
ScenarioConfig doubletScenario(int channel, double t_s, double amplitude_rad, double width_s, double duration_s);

/// y_r(t) = [0, alpha_trim, 0] + the sum of every step with t_s <= t.
Vec3 referenceAt(const ScenarioConfig& scenario, double alpha_trim_rad, double t_s);

}  // namespace fcs
