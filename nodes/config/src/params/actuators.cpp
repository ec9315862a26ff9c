// actuators.yaml: the surface servos (fcs::ActuatorConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl actuatorParams(const ClosedLoopConfig& d) {
  const ActuatorConfig& a = d.plant.actuator;
  return {"actuators",
          "surface servos, the same for aileron, elevator and rudder: second order, rate and position limited",
          {
              number("wn_radps", "rad/s", leftOpen(0, 1000), a.wn_radps, "servo natural frequency"),
              number("zeta", "", leftOpen(0, 10), a.zeta, "servo damping ratio"),
              number("position_limit_deg", "deg", leftOpen(0, 90), degrees(a.position_limit_rad),
                     "|servo position| limit"),
              number("rate_limit_degps", "deg/s", leftOpen(0, 2000), degrees(a.rate_limit_radps), "|servo rate| limit"),
              number("bias_deg", "deg", closed(-10, 10), degrees(a.bias_rad),
                     "surface = servo position + bias; the position sensor does not see it (paper Sec. 4)"),
          },
          {},
          {"Loaded into fcs::ActuatorConfig (control-law.md \"Plant\"; airframe.md \"Propulsion, actuators,",
           "uncertainty\"; paper Table 1)."}};
}

}  // namespace fcs::config
