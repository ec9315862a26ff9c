# Generated from nodes/config/src/params/controller.cpp by fcs_params_doc --config-dir (docs/parameters.md); do not edit.
# DTIBS attitude controller; its period is plant sample_period_s.
# Loaded into fcs::DtibsConfig (control-law.md "DTIBS controller"; paper Sec. 3.2).
c1: 0.98                    # step-1 error contraction per sample, k = (1 - c1)/Ts = 4/s
c2: 0.98                    # step-2 error contraction per sample
g2bar_radps2_per_rad: [60.0, -30.0, -30.0]  # TDC gain diag [a e r]: the paper's diag(60,30,30) with this
                                            # airframe's signs (airframe.md); each nonzero (the controller
                                            # inverts it)
# Command filter 1 on y_r = [phi alpha beta] (Farrell command-filtered backstepping); .inf = no limit.
# The acceleration limit is ours, not the paper's (DtibsConfig::filter1): it keeps a 20 deg roll step
# off the servo rate limit; .inf restores Farrell's/the paper's form.
filter1:
  wn_radps: 8.0             # natural frequency
  zeta: 1.0                 # damping ratio
  magnitude_limit_deg: [60.0, 15.0, 10.0]  # |y_c| limit [phi alpha beta]
  rate_limit_degps: [60.0, 30.0, 30.0]  # |y_c rate| limit [phi alpha beta]
  accel_limit_degps2: [240.0, 240.0, 240.0]  # |y_c acceleration| limit [phi alpha beta]: ours, not the
                                             # paper's (see above)
# Command filter 2 on the raw virtual rate command x2c,raw = [p q r]: no limits (.inf).
filter2:
  wn_radps: 40.0            # natural frequency
  zeta: 0.8                 # damping ratio
  magnitude_limit_degps: [.inf, .inf, .inf]  # |x2c| limit [p q r]
  rate_limit_degps2: [.inf, .inf, .inf]  # |x2c rate| limit [p q r]
  accel_limit_degps3: [.inf, .inf, .inf]  # |x2c acceleration| limit [p q r]
# Robust terms zeta1, zeta2 (paper Eq. 32) and the clamps that keep them from winding up
# (the paper has none; control-law.md "Readings").
robust:
  lambda1_per_sample: [0.005, 0.005, 0.005]  # robust term zeta1 gain lambda1 per sample: 0.005 I
  lambda2_per_sample: [0.05, 0.1, 5e-05]  # robust term zeta2 gain lambda2 per sample: diag(10, 20, 0.01) * Ts
  zeta1_limit_rad: [0.01, 0.01, 0.01]  # |zeta1| bound: 2 rad/s of unmodelled x1_dot at Ts = 5 ms
  zeta2_limit_radps: [0.05, 0.05, 0.05]  # |zeta2| bound: 10 rad/s^2 of unmodelled x2_dot at Ts = 5 ms
# Fil(u_d,prev - u_m), a first-order low-pass the paper never defines (step 2.5).
fil:
  gain: 0.0                 # gain of Fil; 0: off (the paper never defines it)
  alpha: 1.0                # low-pass coefficient per sample; 1 = no filtering
surface_limit_deg: 25.0     # |u_d| saturation, the servo position limit; at most failsafe
                            # validation.surface_max_deg
feed: ekf                   # state fed to the controller: ekf (EKF in) or raw (EKF out; the EKF only
                            # monitored)
