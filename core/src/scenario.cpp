#include "fcs/core/scenario.hpp"

#include <stdexcept>

namespace fcs {

void ScenarioConfig::addStep(double t_s, int channel, double delta_rad) {
  if (n_steps >= kMaxSteps) throw std::length_error("ScenarioConfig: more than 32 reference steps");
  if (channel < 0 || channel > 2) throw std::invalid_argument("ScenarioConfig: channel must be phi, alpha or beta");
  steps[static_cast<std::size_t>(n_steps++)] = {t_s, channel, delta_rad};
}

ScenarioConfig paperScenario() {
  ScenarioConfig s;
  s.addStep(5.0, att::kPhi, deg2rad(20.0));
  s.addStep(40.0, att::kPhi, deg2rad(-40.0));
  s.addStep(28.0, att::kAlpha, deg2rad(2.0));
  s.addStep(30.0, att::kAlpha, deg2rad(-4.0));
  s.addStep(32.0, att::kAlpha, deg2rad(2.0));
  return s;
}

ScenarioConfig stepScenario(int channel, double t_s, double delta_rad, double duration_s) {
  ScenarioConfig s;
  s.duration_s = duration_s;
  s.addStep(t_s, channel, delta_rad);
  return s;
}

ScenarioConfig doubletScenario(int channel, double t_s, double amplitude_rad, double width_s, double duration_s) {
  ScenarioConfig s;
  s.duration_s = duration_s;
  s.addStep(t_s, channel, amplitude_rad);
  s.addStep(t_s + width_s, channel, -2.0 * amplitude_rad);
  s.addStep(t_s + 2.0 * width_s, channel, amplitude_rad);
  return s;
}

Vec3 referenceAt(const ScenarioConfig& s, double alpha_trim_rad, double t) {
  Vec3 r(0.0, alpha_trim_rad, 0.0);
  for (int i = 0; i < s.n_steps; ++i) {
    const ReferenceStep& st = s.steps[static_cast<std::size_t>(i)];
    if (t >= st.t_s - 1e-9) r[st.channel] += st.delta_rad;
  }
  return r;
}

}  // namespace fcs
