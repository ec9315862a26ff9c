// failsafe.yaml: input validation and staleness failsafes (fcs::ValidationConfig, fcs::FailsafeConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl failsafeParams() {
  const Range kAge = leftOpen(0, 10);
  return {"failsafe",
          "input validation of every sample a node reads, and the staleness failsafes",
          {
              number("validation.alpha_beta_max_deg", "deg", leftOpen(0, 180), "30.0",
                     "|alpha|, |beta| of measurements, estimates and references"),
              number("validation.rate_max_radps", "rad/s", leftOpen(0, 1000), "10.0", "|p|, |q|, |r|"),
              number("validation.phi_max_deg", "deg", leftOpen(0, 180), "180.0", "|phi| (and |phi_r|)"),
              number("validation.theta_max_deg", "deg", leftOpen(0, 90), "90.0", "|theta|"),
              number("validation.V_min_mps", "m/s", closed(0, 1000), "0.0", "lowest valid airspeed"),
              number("validation.V_max_mps", "m/s", leftOpen(0, 1000), "100.0",
                     "highest valid airspeed; above V_min_mps"),
              number("validation.h_min_m", "m", closed(-1e4, 1e5), "-1000.0", "lowest valid altitude (up)"),
              number("validation.h_max_m", "m", leftOpen(-1e4, 1e5), "20000.0", "highest valid altitude; above h_min_m"),
              number("validation.surface_max_deg", "deg", leftOpen(0, 90), "25.0",
                     "|servo position|, |surface command|; at least controller surface_limit_deg"),
              number("validation.thrust_max_N", "N", leftOpen(0, 1e6), "1000.0", "0 <= thrust <= this"),
              number("validation.max_future_s", "s", closed(0, 3600), "0.05",
                     "a publish stamp this far ahead of the receiver's clock is rejected"),
              number("validation.max_age_s", "s", leftOpen(0, 3600), "0.5",
                     "realtime: a sample published this long ago is rejected"),
              number("staleness.measurement_max_age_s", "s", kAge, "0.05",
                     "controller: no usable measurement this long -> hold trim surfaces"),
              number("staleness.estimate_max_age_s", "s", kAge, "0.025",
                     "controller, EKF in: no fresh valid estimate this long -> raw measurements"),
              number("staleness.reference_max_age_s", "s", kAge, "0.05",
                     "controller: the last reference is held, and reported stale"),
              number("staleness.command_max_age_s", "s", kAge, "0.025", "plant: no fresh command -> hold the last one"),
              number("staleness.recover_s", "s", closed(0, 10), "0.1",
                     "inputs good this long before the controller returns to a better mode"),
              number("actuators.hold_s", "s", closed(0, 60), "0.2", "hold the last command this long after it went stale"),
              number("actuators.ramp_rate_degps", "deg/s", leftOpen(0, 2000), "20.0",
                     "then ramp every surface to trim at this rate"),
          }};
}

}  // namespace fcs::config
