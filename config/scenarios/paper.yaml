# The paper scenario (control-law.md "The paper scenario"); equals fcs::paperScenario().
# Steps add delta_deg to the reference [phi alpha beta] from t_s on; alpha starts at alpha_trim.
duration_s: 60.0            # run length from trim
trim: {V_mps: 22.0, h_m: 100.0}  # level trim of the actual plant (control-law.md "Plant": "Trim")
steps:
  - {t_s: 5.0, channel: phi, delta_deg: 20.0}     # phi_r 0 -> +20 deg
  - {t_s: 40.0, channel: phi, delta_deg: -40.0}   # phi_r +20 -> -20 deg
  - {t_s: 28.0, channel: alpha, delta_deg: 2.0}   # alpha_r trim -> trim + 2 deg
  - {t_s: 30.0, channel: alpha, delta_deg: -4.0}  # alpha_r -> trim - 2 deg
  - {t_s: 32.0, channel: alpha, delta_deg: 2.0}   # alpha_r back to trim
