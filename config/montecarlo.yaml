# Monte Carlo campaign ranges (fcs_sim montecarlo). Each run draws every value
# uniformly in [min, max] (min == max: fixed), from a generator seeded by
# (--seed, run index), and a noise seed of its own.
uncertainty_F: {min: -0.3, max: 0.3}       # plant = (1 + F) x nominal, F drawn per group: CL CD CY Cl Cm Cn
actuator_bias_deg: {min: -0.5, max: 0.5}   # surface bias the position sensor does not see (all three surfaces)
disturbance_radps: {min: 0.0, max: 0.05}   # constant d1 on phi, alpha, beta dot, drawn per channel
trim_speed_mps: {min: 19.0, max: 25.0}     # trim airspeed the scenario starts from
