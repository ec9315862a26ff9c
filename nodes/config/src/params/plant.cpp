// plant.yaml: sample period, integration, uncertainty and disturbance (fcs::PlantConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl plantParams(const ClosedLoopConfig& d) {
  const PlantConfig& p = d.plant;
  const Range kF = closed(-0.9, 2.0);
  return {"plant",
          "simulated plant: the sample period of every node, integration, uncertainty and disturbance",
          {
              number("sample_period_s", "s", leftOpen(0, 0.1), p.Ts_s,
                     "Ts for everything: plant, EKF, controller (control-law.md \"Notation\")"),
              integer("rk4_substeps", closed(1, 100), p.substeps,
                      "RK4 sub-steps per sample, command held over the sample"),
              number("uncertainty.CL", "", kF, p.scale.CL - 1, "F of the lift coefficient"),
              number("uncertainty.CD", "", kF, p.scale.CD - 1, "F of the drag coefficient"),
              number("uncertainty.CY", "", kF, p.scale.CY - 1, "F of the side-force coefficient"),
              number("uncertainty.Cl", "", kF, p.scale.Cl - 1, "F of the roll-moment coefficient"),
              number("uncertainty.Cm", "", kF, p.scale.Cm - 1, "F of the pitch-moment coefficient"),
              number("uncertainty.Cn", "", kF, p.scale.Cn - 1, "F of the yaw-moment coefficient"),
              vec3("disturbance.d1_radps", "rad/s", closed(-1, 1), p.disturbance.d1_radps,
                   "constant d1 added to [phi_dot, alpha_dot, beta_dot] from t = 0"),
          },
          {},
          {"Loaded into fcs::PlantConfig (airframe.yaml and actuators.yaml fill the rest)."},
          {
              {"uncertainty",
               {"Actual plant coefficients = (1 + F) * nominal, one F per coefficient group; the EKF and the",
                "controller use the nominal model (control-law.md \"Plant\": F = +0.30; also run -0.30; airframe.md)."}},
              {"disturbance",
               {"control-law.md \"Plant\": d1 = 30 mrad/s, the reading of the paper's diag(30,30,30)."}},
          }};
}

}  // namespace fcs::config
