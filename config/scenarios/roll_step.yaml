# Single roll step: phi_r 0 -> +20 deg at 2 s; equals fcs::stepScenario(phi, 2, 20 deg, 10).
duration_s: 10.0            # run length from trim
trim: {V_mps: 22.0, h_m: 100.0}  # level trim (control-law.md "Plant": "Trim")
steps:
  - {t_s: 2.0, channel: phi, delta_deg: 20.0}     # phi_r 0 -> +20 deg
