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
          },
          {},
          {"Loaded into fcs::EkfConfig (control-law.md \"EKF\"). nis_gate: P(chi2_5 > 30) = 1.5e-5, a sound",
           "sensor trips it about once in 18 min at 200 Hz."}};
}

}  // namespace fcs::config
