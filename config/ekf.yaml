# Generated from nodes/config/src/params/ekf.cpp by fcs_params_doc --config-dir (docs/parameters.md); do not edit.
# Extended Kalman filter on x_F = [alpha beta p q r], H = I; its period is plant sample_period_s.
# Loaded into fcs::EkfConfig (control-law.md "EKF"). nis_gate: P(chi2_5 > 30) = 1.5e-5, a sound
# sensor trips it about once in 18 min at 200 Hz.
sigma_alpha_deg: 2.0        # measurement noise sigma of alpha: R = diag(sigma^2)
sigma_beta_deg: 2.0         # measurement noise sigma of beta
sigma_p_degps: 5.0          # measurement noise sigma of p
sigma_q_degps: 5.0          # measurement noise sigma of q
sigma_r_degps: 5.0          # measurement noise sigma of r
qx_factor: 0.02             # process noise Qx = qx_factor * R
qu_sigma_deg: 0.3           # servo position uncertainty: Qu = (qu_sigma)^2 I
joseph_form: true           # covariance update in Joseph form ("Joseph form welcome")
nis_gate: 30.0              # chi-square gate on the NIS (5 dof): above it a measurement is an outlier, not
                            # used, counted
nis_reset_after: 20         # this many outliers in a row: the filter is wrong, restart from the measurement
max_predict_s: 0.05         # without measurements: predict this long, then hold the estimate and report it
                            # invalid
augment: bias               # none: the spec's 5-state filter; bias: add model-error and sensor-bias states,
                            # measure the noise-free phi theta psi h (docs/estimation.md)
bias:
  qx_factor: 0.001          # augment bias: process noise of x_F = bias.qx_factor * R
  sigma_attitude_deg: 0.005  # augment bias: pseudo-noise of the noise-free phi theta psi (their Euler-step
                             # error)
  sigma_h_m: 0.0001         # augment bias: pseudo-noise of the noise-free h (its Euler-step error)
  model_error_walk_degps: 0.5  # augment bias: random walk of the alpha beta phi model-error states
  model_error_walk_degps2: 10.0  # augment bias: random walk of the p q r model-error states
  bias_walk_deg: 0.05       # augment bias: random walk of the sensor-bias states (deg or deg/s)
  bias_sigma0_deg: 0.5      # augment bias: initial sigma of the sensor-bias states (deg or deg/s)
