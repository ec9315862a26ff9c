// actuators.yaml: the surface servos (fcs::ActuatorConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl actuatorParams() {
  return {"actuators",
          "surface servos, the same for aileron, elevator and rudder: second order, rate and position limited",
          {
              number("wn_radps", "rad/s", leftOpen(0, 1000), "100.0", "servo natural frequency"),
              number("zeta", "", leftOpen(0, 10), "0.75", "servo damping ratio"),
              number("position_limit_deg", "deg", leftOpen(0, 90), "25.0", "|servo position| limit"),
              number("rate_limit_degps", "deg/s", leftOpen(0, 2000), "120.0", "|servo rate| limit"),
              number("bias_deg", "deg", closed(-10, 10), "0.3",
                     "surface = servo position + bias; the position sensor does not see it"),
          }};
}

}  // namespace fcs::config
