// plant.yaml: sample period, integration, uncertainty and disturbance (fcs::PlantConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl plantParams() {
  const Range kF = closed(-0.9, 2.0);
  return {"plant",
          "simulated plant: the sample period of every node, integration, uncertainty and disturbance",
          {
              number("sample_period_s", "s", leftOpen(0, 0.1), "0.005",
                     "Ts for everything: plant, EKF, controller (every node's period)"),
              integer("rk4_substeps", closed(1, 100), "1", "RK4 sub-steps per sample, command held over the sample"),
              number("uncertainty.CL", "", kF, "0.3", "F of the lift coefficient: actual = (1 + F) * nominal"),
              number("uncertainty.CD", "", kF, "0.3", "F of the drag coefficient"),
              number("uncertainty.CY", "", kF, "0.3", "F of the side-force coefficient"),
              number("uncertainty.Cl", "", kF, "0.3", "F of the roll-moment coefficient"),
              number("uncertainty.Cm", "", kF, "0.3", "F of the pitch-moment coefficient"),
              number("uncertainty.Cn", "", kF, "0.3", "F of the yaw-moment coefficient"),
              vec3("disturbance.d1_radps", "rad/s", closed(-1, 1), "[0.03, 0.03, 0.03]",
                   "constant d1 added to [phi_dot, alpha_dot, beta_dot] from t = 0"),
          }};
}

}  // namespace fcs::config
