// failsafe.yaml: input validation and staleness failsafes (fcs::ValidationConfig, fcs::FailsafeConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl failsafeParams(const ClosedLoopConfig& d) {
  const ValidationConfig& v = d.validation;
  const FailsafeConfig& f = d.failsafe;
  const FdiConfig& fdi = f.fdi;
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
              boolean("fdi.enabled", fdi.enabled, "EKF (augment bias): isolate a channel whose innovations fail a test"),
              number("fdi.cusum_slack", "sigma", closed(0, 10), fdi.cusum_slack,
                     "CUSUM k: innovation (in sigmas) a sample may carry without adding"),
              number("fdi.cusum_threshold", "sigma", leftOpen(0, 1e6), fdi.cusum_threshold,
                     "CUSUM h: bias step or drift"),
              number("fdi.chi2_window_s", "s", leftOpen(0, 100), fdi.chi2_window_s,
                     "time constant of the mean of squared normalised innovations"),
              number("fdi.chi2_threshold", "", leftOpen(1, 1e6), fdi.chi2_threshold,
                     "that mean above this: noise increase (1 when consistent)"),
              number("fdi.clip_sigma", "sigma", leftOpen(0, 1e3), fdi.clip_sigma,
                     "an innovation enters that mean clipped to this (a gated spike weighs little)"),
              integer("fdi.stuck_samples", closed(2, 100000), fdi.stuck_samples,
                      "a noisy reading repeating exactly this many samples in a row: stuck"),
              number("fdi.stuck_live_fraction", "", leftOpen(0, 10), fdi.stuck_live_fraction,
                     "noisy: its sample-to-sample variance was at least this x 2 sigma_meas^2"),
              number("fdi.delay_window_s", "s", leftOpen(0, 100), fdi.delay_window_s,
                     "time constant of the delay test's sums"),
              number("fdi.delay_threshold", "", leftOpen(0, 1e6), fdi.delay_threshold,
                     "delay GLR (innovation against minus the estimate's rate; chi2, 1 dof, fault-free)"),
              number("fdi.recover_s", "s", closed(0, 3600), fdi.recover_s,
                     "an isolated channel returns after every test stayed this long below ..."),
              number("fdi.recover_fraction", "", leftOpen(0, 1), fdi.recover_fraction, "... this x its threshold"),
          },
          {},
          {"Loaded into fcs::ValidationConfig and fcs::FailsafeConfig (core/include/fcs/core/{validation,failsafe}.hpp;",
           "DESIGN \"Reliability\")."},
          {
              {"validation", {"A sample outside these is rejected, counted on fcs/health, never used."}},
              {"staleness", {"An input older than its max age (or rejected that long) is stale."}},
              {"actuators", {"The plant (actuator side) when the command is stale."}},
              {"fdi", {"Fault detection and isolation on the EKF's alpha beta p q r (core/include/fcs/core/fdi.hpp);",
                       "thresholds from the fault-free Monte Carlo (docs/fault-tolerance.md)."}},
          }};
}

}  // namespace fcs::config
