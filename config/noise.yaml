# Generated from nodes/config/src/params/noise.cpp by fcs_params_doc --config-dir (docs/parameters.md); do not edit.
# Sensor noise injector: every measurement delayed, then Gaussian noise and bias from switch_on_s, and sensor
# faults.
# Loaded into fcs::NoiseConfig (control-law.md "Sensors and noise injector").
switch_on_s: 12.0           # noise and bias are applied from this sample time on ("From t = 12 s")
# Standard deviation per channel (the paper: alpha, beta 2 deg, p, q, r 5 deg/s; the rest
# noise-free).
sigma:
  alpha_deg: 2.0            # standard deviation of the Gaussian noise on the angle of attack
  beta_deg: 2.0             # standard deviation of the Gaussian noise on the sideslip
  p_degps: 5.0              # standard deviation of the Gaussian noise on the roll rate
  q_degps: 5.0              # standard deviation of the Gaussian noise on the pitch rate
  r_degps: 5.0              # standard deviation of the Gaussian noise on the yaw rate
  phi_deg: 0.0              # standard deviation of the Gaussian noise on the roll angle
  theta_deg: 0.0            # standard deviation of the Gaussian noise on the pitch angle
  psi_deg: 0.0              # standard deviation of the Gaussian noise on the heading
  V_mps: 0.0                # standard deviation of the Gaussian noise on the airspeed
  h_m: 0.0                  # standard deviation of the Gaussian noise on the altitude
  servo_a_deg: 0.0          # standard deviation of the Gaussian noise on the aileron servo position u_m
  servo_e_deg: 0.0          # standard deviation of the Gaussian noise on the elevator servo position u_m
  servo_r_deg: 0.0          # standard deviation of the Gaussian noise on the rudder servo position u_m
# Mean bias per channel (the paper: +0.2 deg, deg/s on alpha, beta, p, q, r).
bias:
  alpha_deg: 0.2            # mean bias on the angle of attack
  beta_deg: 0.2             # mean bias on the sideslip
  p_degps: 0.2              # mean bias on the roll rate
  q_degps: 0.2              # mean bias on the pitch rate
  r_degps: 0.2              # mean bias on the yaw rate
  phi_deg: 0.0              # mean bias on the roll angle
  theta_deg: 0.0            # mean bias on the pitch angle
  psi_deg: 0.0              # mean bias on the heading
  V_mps: 0.0                # mean bias on the airspeed
  h_m: 0.0                  # mean bias on the altitude
  servo_a_deg: 0.0          # mean bias on the aileron servo position u_m
  servo_e_deg: 0.0          # mean bias on the elevator servo position u_m
  servo_r_deg: 0.0          # mean bias on the rudder servo position u_m
delay_samples: 1            # every measurement reaches its consumer this many samples late ("one sample
                            # late"); with a delay fault's delay_samples at most 64
seed: 1                     # RNG seed (unsigned 64-bit); the EKF-in and EKF-out runs see the same noise
                            # sequence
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
