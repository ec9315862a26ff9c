// controller.yaml: the DTIBS attitude controller (fcs::DtibsConfig, feed).
#include "declare.hpp"

namespace fcs::config {

FileDecl controllerParams() {
  const Range kLimit = leftOpen(0, kNoLimit);  // .inf: no limit
  return {"controller",
          "DTIBS attitude controller; its period is plant sample_period_s",
          {
              number("c1", "", openRange(0, 1), "0.98", "step-1 error contraction per sample, k = (1 - c1)/Ts"),
              number("c2", "", openRange(0, 1), "0.98", "step-2 error contraction per sample"),
              vec3("g2bar_radps2_per_rad", "rad/s^2/rad", closed(-1e4, 1e4), "[60.0, -30.0, -30.0]",
                   "TDC gain diag [a e r]; each nonzero (the controller inverts it)"),
              number("filter1.wn_radps", "rad/s", leftOpen(0, 1000), "8.0", "command filter 1 (on y_r): natural frequency"),
              number("filter1.zeta", "", leftOpen(0, 10), "1.0", "command filter 1: damping ratio"),
              vec3("filter1.magnitude_limit_deg", "deg", kLimit, "[60.0, 15.0, 10.0]",
                   "command filter 1: |y_c| limit [phi alpha beta]; .inf = none"),
              vec3("filter1.rate_limit_degps", "deg/s", kLimit, "[60.0, 30.0, 30.0]",
                   "command filter 1: |y_c rate| limit [phi alpha beta]; .inf = none"),
              vec3("filter1.accel_limit_degps2", "deg/s^2", kLimit, "[240.0, 240.0, 240.0]",
                   "command filter 1: |y_c acceleration| limit [phi alpha beta]; .inf = none"),
              number("filter2.wn_radps", "rad/s", leftOpen(0, 1000), "40.0",
                     "command filter 2 (on the raw x2c = [p q r]): natural frequency"),
              number("filter2.zeta", "", leftOpen(0, 10), "0.8", "command filter 2: damping ratio"),
              vec3("filter2.magnitude_limit_degps", "deg/s", kLimit, "[.inf, .inf, .inf]",
                   "command filter 2: |x2c| limit [p q r]; .inf = none"),
              vec3("filter2.rate_limit_degps2", "deg/s^2", kLimit, "[.inf, .inf, .inf]",
                   "command filter 2: |x2c rate| limit [p q r]; .inf = none"),
              vec3("filter2.accel_limit_degps3", "deg/s^3", kLimit, "[.inf, .inf, .inf]",
                   "command filter 2: |x2c acceleration| limit [p q r]; .inf = none"),
              vec3("robust.lambda1_per_sample", "1/sample", closed(0, 2), "[0.005, 0.005, 0.005]",
                   "robust term zeta1 gain lambda1 per sample"),
              vec3("robust.lambda2_per_sample", "1/sample", closed(0, 2), "[0.05, 0.1, 5.0e-5]",
                   "robust term zeta2 gain lambda2 per sample"),
              vec3("robust.zeta1_limit_rad", "rad", leftOpen(0, 10), "[0.01, 0.01, 0.01]",
                   "|zeta1| bound, against wind-up"),
              vec3("robust.zeta2_limit_radps", "rad/s", leftOpen(0, 10), "[0.05, 0.05, 0.05]",
                   "|zeta2| bound, against wind-up"),
              number("fil.gain", "", closed(0, 1), "0.0", "gain of Fil(u_d,prev - u_m); 0: off"),
              number("fil.alpha", "", leftOpen(0, 1), "1.0", "Fil's low-pass coefficient per sample; 1 = no filtering"),
              number("surface_limit_deg", "deg", leftOpen(0, 90), "25.0",
                     "|u_d| saturation; at most failsafe validation.surface_max_deg"),
              choice("feed", {"ekf", "raw"}, "ekf",
                     "state fed to the controller: ekf (EKF in) or raw (EKF out; the EKF only monitored)"),
          }};
}

}  // namespace fcs::config
