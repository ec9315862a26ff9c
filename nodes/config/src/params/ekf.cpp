// ekf.yaml: the extended Kalman filter on x_F = [alpha beta p q r] (fcs::EkfConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl ekfParams() {
  return {"ekf",
          "extended Kalman filter on x_F = [alpha beta p q r], H = I; its period is plant sample_period_s",
          {
              number("sigma_alpha_deg", "deg", leftOpen(0, 90), "2.0", "measurement noise sigma of alpha: R = diag(sigma^2)"),
              number("sigma_beta_deg", "deg", leftOpen(0, 90), "2.0", "measurement noise sigma of beta"),
              number("sigma_p_degps", "deg/s", leftOpen(0, 1000), "5.0", "measurement noise sigma of p"),
              number("sigma_q_degps", "deg/s", leftOpen(0, 1000), "5.0", "measurement noise sigma of q"),
              number("sigma_r_degps", "deg/s", leftOpen(0, 1000), "5.0", "measurement noise sigma of r"),
              number("qx_factor", "", closed(0, 100), "0.02", "process noise Qx = qx_factor * R"),
              number("qu_sigma_deg", "deg", closed(0, 25), "0.3", "servo position uncertainty: Qu = (qu_sigma)^2 I"),
              boolean("joseph_form", "true", "covariance update in Joseph form"),
              number("nis_gate", "", leftOpen(0, kNoLimit), "30.0",
                     "chi-square gate on the NIS (5 dof): above it a measurement is an outlier, not used, counted"),
              integer("nis_reset_after", closed(1, 100000), "20",
                      "this many outliers in a row: the filter is wrong, restart from the measurement"),
              number("max_predict_s", "s", closed(0, 10), "0.05",
                     "without measurements: predict this long, then hold the estimate and report it invalid"),
          }};
}

}  // namespace fcs::config
