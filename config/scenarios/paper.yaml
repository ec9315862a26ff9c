# Generated from nodes/config/src/params/scenario.cpp by fcs_params_doc --config-dir (docs/parameters.md); do not edit.
# One scenario (--scenario NAME; --param scenario.KEY=VALUE): run length, trim and reference steps; each file
# has values of its own, the defaults are those of the paper scenario (scenarios/paper.yaml).
# The paper scenario (control-law.md "The paper scenario"): phi_r 0 -> +20 deg at 5 s, +20 -> -20 deg at
# 40 s; alpha_r +2 deg at 28 s, -2 deg (from trim) at 30 s, back at 32 s; beta_r = 0.
duration_s: 60.0            # run length from trim; at least one sample of plant sample_period_s
# Level trim of the actual plant (control-law.md "Plant": "Trim").
trim:
  V_mps: 22.0               # airspeed of the level trim
  h_m: 100.0                # altitude of the level trim
# Each step adds delta_deg to the reference [phi alpha beta] from t_s on; alpha starts at alpha_trim.
steps:
  - {t_s: 5.0, channel: phi, delta_deg: 20.0}
  - {t_s: 40.0, channel: phi, delta_deg: -40.0}
  - {t_s: 28.0, channel: alpha, delta_deg: 2.0}
  - {t_s: 30.0, channel: alpha, delta_deg: -4.0}
  - {t_s: 32.0, channel: alpha, delta_deg: 2.0}
