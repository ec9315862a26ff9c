# Sensor noise injector: delay, then Gaussian noise and bias from the switch-on time.
# Loaded into fcs::NoiseConfig (control-law.md "Sensors and noise injector").
switch_on_s: 12.0           # noise and bias are applied from this time on ("From t = 12 s")
# Standard deviation per channel; alpha, beta 2 deg and p, q, r 5 deg/s, the rest noise-free by default.
sigma:
  alpha_deg: 2.0            # angle of attack
  beta_deg: 2.0             # sideslip
  p_degps: 5.0              # roll rate
  q_degps: 5.0              # pitch rate
  r_degps: 5.0              # yaw rate
  phi_deg: 0.0              # roll angle (noise-free)
  theta_deg: 0.0            # pitch angle (noise-free)
  psi_deg: 0.0              # heading (noise-free)
  V_mps: 0.0                # airspeed (noise-free)
  h_m: 0.0                  # altitude (noise-free)
  servo_a_deg: 0.0          # aileron servo position u_m (noise-free)
  servo_e_deg: 0.0          # elevator servo position u_m (noise-free)
  servo_r_deg: 0.0          # rudder servo position u_m (noise-free)
# Mean bias per channel; +0.2 (deg, deg/s) on alpha, beta, p, q, r, the rest unbiased by default.
bias:
  alpha_deg: 0.2            # angle of attack
  beta_deg: 0.2             # sideslip
  p_degps: 0.2              # roll rate
  q_degps: 0.2              # pitch rate
  r_degps: 0.2              # yaw rate
  phi_deg: 0.0              # roll angle
  theta_deg: 0.0            # pitch angle
  psi_deg: 0.0              # heading
  V_mps: 0.0                # airspeed
  h_m: 0.0                  # altitude
  servo_a_deg: 0.0          # aileron servo position
  servo_e_deg: 0.0          # elevator servo position
  servo_r_deg: 0.0          # rudder servo position
delay_samples: 1            # every measurement reaches its consumer this many samples late ("one sample late"), 0..64
seed: 1                     # RNG seed; the EKF-in and EKF-out runs see the same noise sequence
# Fault modes (sensor_faults.hpp), none by default; switchable while running with fcs_fault.
# Each: kind (dropout | stuck | spike | delay | bias), channels (alpha beta p q r phi theta psi V h
# servo_a servo_e servo_r), start_s, end_s (.inf: to the end) of sample time, and per kind:
#   dropout: probability (a burst starts at a sample), burst_samples (samples lost per burst)
#   spike:   probability (per sample), magnitude (deg, deg/s, m/s or m; random sign)
#   bias:    magnitude (a step added from start_s)
#   delay:   delay_samples (added to delay_samples above; their sum at most 64)
#   stuck:   nothing more (the channel keeps its value at start_s)
# A dropped channel reads NaN: consumers reject the whole sample and fall back.
# e.g. - {kind: dropout, channels: [alpha, beta, p, q, r], start_s: 20, end_s: 22, probability: 0.2, burst_samples: 5}
faults: []
