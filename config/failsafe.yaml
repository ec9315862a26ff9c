# Generated from nodes/config/src/params/failsafe.cpp by fcs_params_doc --config-dir (docs/parameters.md); do not edit.
# Input validation of every sample a node reads, and the staleness failsafes.
# Loaded into fcs::ValidationConfig and fcs::FailsafeConfig (core/include/fcs/core/{validation,failsafe}.hpp;
# DESIGN "Reliability").
# A sample outside these is rejected, counted on fcs/health, never used.
validation:
  alpha_beta_max_deg: 30.0  # |alpha|, |beta| of measurements, estimates and references
  rate_max_radps: 10.0      # |p|, |q|, |r|
  phi_max_deg: 180.0        # |phi| (and |phi_r|)
  theta_max_deg: 90.0       # |theta|
  V_min_mps: 0.0            # lowest valid airspeed
  V_max_mps: 100.0          # highest valid airspeed; above V_min_mps
  h_min_m: -1000.0          # lowest valid altitude (up)
  h_max_m: 20000.0          # highest valid altitude; above h_min_m
  surface_max_deg: 25.0     # |servo position|, |surface command|; at least controller surface_limit_deg
  thrust_max_N: 1000.0      # 0 <= thrust <= this
  max_future_s: 0.05        # a publish stamp this far ahead of the receiver's clock is rejected (clock skew
                            # across hosts counts here)
  max_age_s: 0.5            # realtime: a sample published this long ago is rejected (lockstep never checks
                            # age)
# An input older than its max age (or rejected that long) is stale.
staleness:
  measurement_max_age_s: 0.05  # controller: no usable measurement this long -> hold trim surfaces (10
                               # periods)
  estimate_max_age_s: 0.025  # controller, EKF in: no fresh valid estimate this long -> raw measurements (5
                             # periods)
  reference_max_age_s: 0.05  # controller: the last reference is held, and reported stale
  command_max_age_s: 0.025  # plant: no fresh command -> hold the last one (5 periods)
  recover_s: 0.1            # inputs good this long before the controller returns to a better mode
# The plant (actuator side) when the command is stale.
actuators:
  hold_s: 0.2               # hold the last command this long after it went stale
  ramp_rate_degps: 20.0     # then ramp every surface to trim at this rate
# Fault detection and isolation on the EKF's alpha beta p q r (core/include/fcs/core/fdi.hpp);
# thresholds from the fault-free Monte Carlo (docs/fault-tolerance.md).
fdi:
  enabled: true             # EKF (augment bias): isolate a channel whose innovations fail a test
  cusum_slack: 0.5          # CUSUM k: innovation (in sigmas) a sample may carry without adding
  cusum_threshold: 50.0     # CUSUM h: bias step or drift
  chi2_window_s: 1.0        # time constant of the mean of squared normalised innovations
  chi2_threshold: 2.0       # that mean above this: noise increase (1 when consistent)
  clip_sigma: 4.0           # an innovation enters that mean clipped to this (a gated spike weighs little)
  stuck_samples: 10         # a noisy reading repeating exactly this many samples in a row: stuck
  stuck_live_fraction: 0.25  # noisy: its sample-to-sample variance was at least this x 2 sigma_meas^2
  delay_window_s: 0.5       # time constant of the delay test's sums
  delay_threshold: 80.0     # delay GLR (innovation against minus the estimate's rate; chi2, 1 dof,
                            # fault-free)
  recover_s: 2.0            # an isolated channel returns after every test stayed this long below ...
  recover_fraction: 0.5     # ... this x its threshold
