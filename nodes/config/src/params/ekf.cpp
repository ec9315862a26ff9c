// ekf.yaml: the extended Kalman filter on x_F = [alpha beta p q r] (fcs::EkfConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl ekfParams(const ClosedLoopConfig& d) {
  const EkfConfig& e = d.ekf;
  return {"ekf",
          "extended Kalman filter on x_F = [alpha beta p q r], H = I; its period is plant sample_period_s",
          {
              number("sigma_alpha_deg", "deg", leftOpen(0, 90), degrees(e.sigma_meas[0]),
                     "measurement noise sigma of alpha: R = diag(sigma^2)"),
              number("sigma_beta_deg", "deg", leftOpen(0, 90), degrees(e.sigma_meas[1]),
                     "measurement noise sigma of beta"),
              number("sigma_p_degps", "deg/s", leftOpen(0, 1000), degrees(e.sigma_meas[2]),
                     "measurement noise sigma of p"),
              number("sigma_q_degps", "deg/s", leftOpen(0, 1000), degrees(e.sigma_meas[3]),
                     "measurement noise sigma of q"),
              number("sigma_r_degps", "deg/s", leftOpen(0, 1000), degrees(e.sigma_meas[4]),
                     "measurement noise sigma of r"),
              number("qx_factor", "", closed(0, 100), e.qx_factor, "process noise Qx = qx_factor * R"),
              number("qu_sigma_deg", "deg", closed(0, 25), degrees(e.qu_sigma_rad),
                     "servo position uncertainty: Qu = (qu_sigma)^2 I"),
              boolean("joseph_form", e.joseph_form, "covariance update in Joseph form (\"Joseph form welcome\")"),
              number("nis_gate", "", leftOpen(0, kNoLimit), e.nis_gate,
                     "chi-square gate on the NIS (5 dof): above it a measurement is an outlier, not used, counted"),
              integer("nis_reset_after", closed(1, 100000), e.nis_reset_after,
                      "this many outliers in a row: the filter is wrong, restart from the measurement"),
              number("max_predict_s", "s", closed(0, 10), e.max_predict_s,
                     "without measurements: predict this long, then hold the estimate and report it invalid"),
              choice("augment", {"none", "bias"}, e.augment == EkfAugment::kNone ? 0 : 1,
                     "none: the spec's 5-state filter; bias: add model-error and sensor-bias states, measure the "
                     "noise-free phi theta psi h (docs/estimation.md)"),
              number("bias.qx_factor", "", closed(0, 100), e.bias_qx_factor,
                     "augment bias: process noise of x_F = bias.qx_factor * R"),
              number("bias.sigma_attitude_deg", "deg", leftOpen(0, 10), degrees(e.sigma_attitude_rad),
                     "augment bias: pseudo-noise of the noise-free phi theta psi (their Euler-step error)"),
              number("bias.sigma_h_m", "m", leftOpen(0, 100), e.sigma_h_m,
                     "augment bias: pseudo-noise of the noise-free h (its Euler-step error)"),
              number("bias.model_error_walk_degps", "deg/s/sqrt(s)", closed(0, 1000), degrees(e.model_error_walk_radps),
                     "augment bias: random walk of the alpha beta phi model-error states"),
              number("bias.model_error_walk_degps2", "deg/s^2/sqrt(s)", closed(0, 100000),
                     degrees(e.model_error_walk_radps2), "augment bias: random walk of the p q r model-error states"),
              number("bias.bias_walk_deg", "deg/sqrt(s)", closed(0, 100), degrees(e.bias_walk),
                     "augment bias: random walk of the sensor-bias states (deg or deg/s)"),
              number("bias.bias_sigma0_deg", "deg", leftOpen(0, 90), degrees(e.bias_sigma0),
                     "augment bias: initial sigma of the sensor-bias states (deg or deg/s)"),
          },
          {},
          {"Loaded into fcs::EkfConfig (control-law.md \"EKF\"). nis_gate: P(chi2_5 > 30) = 1.5e-5, a sound",
           "sensor trips it about once in 18 min at 200 Hz."}};
}

}  // namespace fcs::config
