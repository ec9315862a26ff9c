// controller.yaml: the DTIBS attitude controller (fcs::DtibsConfig, feed).
#include "declare.hpp"

namespace fcs::config {

FileDecl controllerParams(const ClosedLoopConfig& d) {
  const DtibsConfig& c = d.controller;
  const Range kLimit = leftOpen(0, kNoLimit);  // .inf: no limit
  const CommandFilterConfig none;  // the core's "no limit" values
  return {"controller",
          "DTIBS attitude controller; its period is plant sample_period_s",
          {
              number("c1", "", openRange(0, 1), c.c1, "step-1 error contraction per sample, k = (1 - c1)/Ts = 4/s"),
              number("c2", "", openRange(0, 1), c.c2, "step-2 error contraction per sample"),
              vec3("g2bar_radps2_per_rad", "rad/s^2/rad", closed(-1e4, 1e4), c.g2bar,
                   "TDC gain diag [a e r]: the paper's diag(60,30,30) with this airframe's signs (airframe.md); each "
                   "nonzero (the controller inverts it)"),
              number("filter1.wn_radps", "rad/s", leftOpen(0, 1000), c.filter1.wn_radps, "natural frequency"),
              number("filter1.zeta", "", leftOpen(0, 10), c.filter1.zeta, "damping ratio"),
              vec3("filter1.magnitude_limit_deg", "deg", kLimit, degrees(c.filter1.magnitude_limit, none.magnitude_limit),
                   "|y_c| limit [phi alpha beta]"),
              vec3("filter1.rate_limit_degps", "deg/s", kLimit, degrees(c.filter1.rate_limit, none.rate_limit),
                   "|y_c rate| limit [phi alpha beta]"),
              vec3("filter1.accel_limit_degps2", "deg/s^2", kLimit, degrees(c.filter1.accel_limit, none.accel_limit),
                   "|y_c acceleration| limit [phi alpha beta]: ours, not the paper's (see above)"),
              number("filter2.wn_radps", "rad/s", leftOpen(0, 1000), c.filter2.wn_radps, "natural frequency"),
              number("filter2.zeta", "", leftOpen(0, 10), c.filter2.zeta, "damping ratio"),
              vec3("filter2.magnitude_limit_degps", "deg/s", kLimit,
                   degrees(c.filter2.magnitude_limit, none.magnitude_limit), "|x2c| limit [p q r]"),
              vec3("filter2.rate_limit_degps2", "deg/s^2", kLimit, degrees(c.filter2.rate_limit, none.rate_limit),
                   "|x2c rate| limit [p q r]"),
              vec3("filter2.accel_limit_degps3", "deg/s^3", kLimit, degrees(c.filter2.accel_limit, none.accel_limit),
                   "|x2c acceleration| limit [p q r]"),
              vec3("robust.lambda1_per_sample", "1/sample", closed(0, 2), c.lambda1,
                   "robust term zeta1 gain lambda1 per sample: 0.005 I"),
              vec3("robust.lambda2_per_sample", "1/sample", closed(0, 2), c.lambda2,
                   "robust term zeta2 gain lambda2 per sample: diag(10, 20, 0.01) * Ts"),
              vec3("robust.zeta1_limit_rad", "rad", leftOpen(0, 10), c.zeta1_limit_rad,
                   "|zeta1| bound: 2 rad/s of unmodelled x1_dot at Ts = 5 ms"),
              vec3("robust.zeta2_limit_radps", "rad/s", leftOpen(0, 10), c.zeta2_limit_radps,
                   "|zeta2| bound: 10 rad/s^2 of unmodelled x2_dot at Ts = 5 ms"),
              number("fil.gain", "", closed(0, 1), c.fil_gain, "gain of Fil; 0: off (the paper never defines it)"),
              number("fil.alpha", "", leftOpen(0, 1), c.fil_alpha, "low-pass coefficient per sample; 1 = no filtering"),
              number("surface_limit_deg", "deg", leftOpen(0, 90), degrees(c.surface_limit_rad),
                     "|u_d| saturation, the servo position limit; at most failsafe validation.surface_max_deg"),
              choice("feed", {"ekf", "raw"}, d.feed == ControllerFeed::kEkf ? 0 : 1,
                     "state fed to the controller: ekf (EKF in) or raw (EKF out; the EKF only monitored)"),
          },
          {},
          {"Loaded into fcs::DtibsConfig (control-law.md \"DTIBS controller\"; paper Sec. 3.2)."},
          {
              {"filter1",
               {"Command filter 1 on y_r = [phi alpha beta] (Farrell command-filtered backstepping); .inf = no limit.",
                "The acceleration limit is ours, not the paper's (DtibsConfig::filter1): it keeps a 20 deg roll step",
                "off the servo rate limit; .inf restores Farrell's/the paper's form."}},
              {"filter2", {"Command filter 2 on the raw virtual rate command x2c,raw = [p q r]: no limits (.inf)."}},
              {"robust",
               {"Robust terms zeta1, zeta2 (paper Eq. 32) and the clamps that keep them from winding up",
                "(the paper has none; control-law.md \"Readings\")."}},
              {"fil", {"Fil(u_d,prev - u_m), a first-order low-pass the paper never defines (step 2.5)."}},
          }};
}

}  // namespace fcs::config
