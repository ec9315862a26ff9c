# Generated from nodes/config/src/params/plant.cpp by fcs_params_doc --config-dir (docs/parameters.md); do not edit.
# Simulated plant: the sample period of every node, integration, uncertainty and disturbance.
# Loaded into fcs::PlantConfig (airframe.yaml and actuators.yaml fill the rest).
sample_period_s: 0.005      # Ts for everything: plant, EKF, controller (control-law.md "Notation")
rk4_substeps: 1             # RK4 sub-steps per sample, command held over the sample
# Actual plant coefficients = (1 + F) * nominal, one F per coefficient group; the EKF and the
# controller use the nominal model (control-law.md "Plant": F = +0.30; also run -0.30; airframe.md).
uncertainty:
  CL: 0.3                   # F of the lift coefficient
  CD: 0.3                   # F of the drag coefficient
  CY: 0.3                   # F of the side-force coefficient
  Cl: 0.3                   # F of the roll-moment coefficient
  Cm: 0.3                   # F of the pitch-moment coefficient
  Cn: 0.3                   # F of the yaw-moment coefficient
# control-law.md "Plant": d1 = 30 mrad/s, the reading of the paper's diag(30,30,30).
disturbance:
  d1_radps: [0.03, 0.03, 0.03]  # constant d1 added to [phi_dot, alpha_dot, beta_dot] from t = 0
