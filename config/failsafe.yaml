# Input validation and staleness failsafes of every consumer (DESIGN "Reliability").
# Loaded into fcs::ValidationConfig and fcs::FailsafeConfig (core/include/fcs/core/{validation,failsafe}.hpp).
validation:                 # a sample outside these is rejected, counted on fcs/health, never used
  alpha_beta_max_deg: 30.0  # |alpha|, |beta| of measurements, estimates and references
  rate_max_radps: 10.0      # |p|, |q|, |r|
  phi_max_deg: 180.0        # |phi| (and |phi_r|)
  theta_max_deg: 90.0       # |theta| (psi, the unwrapped heading, only needs to be finite)
  V_min_mps: 0.0            # airspeed range
  V_max_mps: 100.0
  h_min_m: -1000.0          # altitude range (up)
  h_max_m: 20000.0
  surface_max_deg: 25.0     # |servo position|, |surface command|; at least controller.yaml surface_limit_deg
  thrust_max_N: 1000.0      # 0 <= thrust <= this
  max_future_s: 0.05        # publish stamp ahead of the receiver's clock (clock skew across hosts counts here)
  max_age_s: 0.5            # realtime: publish stamp older than this (lockstep never checks age)
staleness:                  # an input older than its max age (or rejected that long) is stale
  measurement_max_age_s: 0.05  # controller: no usable measurement -> hold trim surfaces (10 periods)
  estimate_max_age_s: 0.025    # controller, EKF in: no fresh valid estimate -> raw measurements (5 periods)
  reference_max_age_s: 0.05    # controller: the last reference is held, and reported stale
  command_max_age_s: 0.025     # plant: no fresh command -> hold the last one (5 periods)
  recover_s: 0.1               # inputs good this long before the controller returns to a better mode
actuators:                  # the plant (actuator side) when the command is stale
  hold_s: 0.2               # hold the last command this long after it went stale ...
  ramp_rate_degps: 20.0     # ... then ramp every surface to trim at this rate
