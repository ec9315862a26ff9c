// scenarios/*.yaml: a run's length, trim and reference steps (fcs::ScenarioConfig). Every
// scenario file holds these keys with values of its own; the defaults are the paper scenario's.
#include <string>

#include "declare.hpp"
#include "fcs/core/scenario.hpp"

namespace fcs::config {

FileDecl scenarioParams() {
  return {"scenario",
          "one scenario (--scenario NAME; --param scenario.KEY=VALUE): run length, trim and reference steps; "
          "each file has values of its own, the defaults are those of the paper scenario (scenarios/paper.yaml)",
          {
              number("duration_s", "s", leftOpen(0, 86400), "60.0",
                     "run length from trim; at least one sample of plant sample_period_s"),
              number("trim.V_mps", "m/s", leftOpen(0, 100), "22.0", "airspeed of the level trim"),
              number("trim.h_m", "m", closed(0, 10000), "100.0", "altitude of the level trim"),
          },
          {{"steps", "reference steps, at most " + std::to_string(ScenarioConfig::kMaxSteps) +
                         "; each: t_s in [0, duration_s], channel (phi, alpha, beta) and delta_deg in [-180, 180], "
                         "added to that reference from t_s on"}}};
}

}  // namespace fcs::config
