// failsafe.yaml: input validation and staleness failsafes (fcs::ValidationConfig, fcs::FailsafeConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl failsafeParams(const ClosedLoopConfig& d) {
  const ValidationConfig& v = d.validation;
  const FailsafeConfig& f = d.failsafe;
  const Range kAge = leftOpen(0, 10);
  return {"failsafe",
          "input validation of every sample a node reads, and the staleness failsafes",
          {
              number("validation.alpha_beta_max_deg", "deg", leftOpen(0, 180), degrees(v.alpha_beta_max_rad),
                     "|alpha|, |beta| of measurements, estimates and references"),
              number("validation.rate_max_radps", "rad/s", leftOpen(0, 1000), v.rate_max_radps, "|p|, |q|, |r|"),
              number("validation.phi_max_deg", "deg", leftOpen(0, 180), degrees(v.phi_max_rad), "|phi| (and |phi_r|)"),
              number("validation.theta_max_deg", "deg", leftOpen(0, 90), degrees(v.theta_max_rad), "|theta|"),
              number("validation.V_min_mps", "m/s", closed(0, 1000), v.V_min_mps, "lowest valid airspeed"),
              number("validation.V_max_mps", "m/s", leftOpen(0, 1000), v.V_max_mps,
                     "highest valid airspeed; above V_min_mps"),
              number("validation.h_min_m", "m", closed(-1e4, 1e5), v.h_min_m, "lowest valid altitude (up)"),
              number("validation.h_max_m", "m", leftOpen(-1e4, 1e5), v.h_max_m, "highest valid altitude; above h_min_m"),
              number("validation.surface_max_deg", "deg", leftOpen(0, 90), degrees(v.surface_max_rad),
                     "|servo position|, |surface command|; at least controller surface_limit_deg"),
              number("validation.thrust_max_N", "N", leftOpen(0, 1e6), v.thrust_max_N, "0 <= thrust <= this"),
              number("validation.max_future_s", "s", closed(0, 3600), v.max_future_s,
                     "a publish stamp this far ahead of the receiver's clock is rejected (clock skew across hosts counts here)"),
              number("validation.max_age_s", "s", leftOpen(0, 3600), v.max_age_s,
                     "realtime: a sample published this long ago is rejected (lockstep never checks age)"),
              number("staleness.measurement_max_age_s", "s", kAge, f.measurement_max_age_s,
                     "controller: no usable measurement this long -> hold trim surfaces (10 periods)"),
              number("staleness.estimate_max_age_s", "s", kAge, f.estimate_max_age_s,
                     "controller, EKF in: no fresh valid estimate this long -> raw measurements (5 periods)"),
              number("staleness.reference_max_age_s", "s", kAge, f.reference_max_age_s,
                     "controller: the last reference is held, and reported stale"),
              number("staleness.command_max_age_s", "s", kAge, f.command_max_age_s, "plant: no fresh command -> hold the last one (5 periods)"),
              number("staleness.recover_s", "s", closed(0, 10), f.recover_s,
                     "inputs good this long before the controller returns to a better mode"),
              number("actuators.hold_s", "s", closed(0, 60), f.hold_s, "hold the last command this long after it went stale"),
              number("actuators.ramp_rate_degps", "deg/s", leftOpen(0, 2000), degrees(f.ramp_rate_radps),
                     "then ramp every surface to trim at this rate"),
          },
          {},
          {"Loaded into fcs::ValidationConfig and fcs::FailsafeConfig (core/include/fcs/core/{validation,failsafe}.hpp;",
           "DESIGN \"Reliability\")."},
          {
              {"validation", {"A sample outside these is rejected, counted on fcs/health, never used."}},
              {"staleness", {"An input older than its max age (or rejected that long) is stale."}},
              {"actuators", {"The plant (actuator side) when the command is stale."}},
          }};
}

}  // namespace fcs::config
