# Alpha doublet: +2 deg at 3 s, -2 deg at 5 s, back to trim at 7 s;
# equals fcs::doubletScenario(alpha, 3, 2 deg, 2, 12).
duration_s: 12.0            # run length from trim
trim: {V_mps: 22.0, h_m: 100.0}  # level trim (control-law.md "Plant": "Trim")
steps:
  - {t_s: 3.0, channel: alpha, delta_deg: 2.0}    # alpha_r trim -> trim + 2 deg
  - {t_s: 5.0, channel: alpha, delta_deg: -4.0}   # alpha_r -> trim - 2 deg
  - {t_s: 7.0, channel: alpha, delta_deg: 2.0}    # alpha_r back to trim
