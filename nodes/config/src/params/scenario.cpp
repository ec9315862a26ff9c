// scenarios/*.yaml: a run's length, trim and reference steps (fcs::ScenarioConfig). Every
// scenario file holds these keys with values of its own; the defaults are the paper
// scenario's (ClosedLoopConfig's, fcs::paperScenario()), and scenarios/paper.yaml is
// generated from them.
#include <string>

#include "declare.hpp"
#include "fcs/core/scenario.hpp"

namespace fcs::config {
namespace {

/// The channel names of the file, in att::Index order (load.cpp reads them the same way).
const char* const kChannelNames[] = {"phi", "alpha", "beta"};

/// One "  - {t_s: ..., channel: ..., delta_deg: ...}" line per step of `s`.
std::string stepsYaml(const ScenarioConfig& s) {
  if (s.n_steps == 0) return "[]";
  std::string out;
  for (int i = 0; i < s.n_steps; ++i) {
    const ReferenceStep& step = s.steps[static_cast<std::size_t>(i)];
    out += std::string(out.empty() ? "" : "\n") + "  - {t_s: " + yamlNumber(step.t_s) + ", channel: " +
           kChannelNames[step.channel] + ", delta_deg: " + yamlNumber(degrees(step.delta_rad)) + "}";
  }
  return out;
}

}  // namespace

FileDecl scenarioParams(const ClosedLoopConfig& d) {
  const ScenarioConfig& s = d.scenario;
  return {"scenario",
          "one scenario (--scenario NAME; --param scenario.KEY=VALUE): run length, trim and reference steps; "
          "each file has values of its own, the defaults are those of the paper scenario (scenarios/paper.yaml)",
          {
              number("duration_s", "s", leftOpen(0, 86400), s.duration_s,
                     "run length from trim; at least one sample of plant sample_period_s"),
              number("trim.V_mps", "m/s", leftOpen(0, 100), s.trim.V_mps, "airspeed of the level trim"),
              number("trim.h_m", "m", closed(0, 10000), s.trim.h_m, "altitude of the level trim"),
          },
          {{"steps",
            "reference steps, at most " + std::to_string(ScenarioConfig::kMaxSteps) +
                "; each: t_s in [0, duration_s], channel (phi, alpha, beta) and delta_deg in [-180, 180], added to "
                "that reference from t_s on",
            stepsYaml(s),
            {"Each step adds delta_deg to the reference [phi alpha beta] from t_s on; alpha starts at alpha_trim."}}},
          {"The paper scenario (control-law.md \"The paper scenario\"): phi_r 0 -> +20 deg at 5 s, +20 -> -20 deg at",
           "40 s; alpha_r +2 deg at 28 s, -2 deg (from trim) at 30 s, back at 32 s; beta_r = 0."},
          {{"trim", {"Level trim of the actual plant (control-law.md \"Plant\": \"Trim\")."}}}};
}

}  // namespace fcs::config
