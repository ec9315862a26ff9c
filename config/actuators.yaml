# Generated from nodes/config/src/params/actuators.cpp by fcs_params_doc --config-dir (docs/parameters.md); do not edit.
# Surface servos, the same for aileron, elevator and rudder: second order, rate and position limited.
# Loaded into fcs::ActuatorConfig (control-law.md "Plant"; airframe.md "Propulsion, actuators,
# uncertainty"; paper Table 1).
wn_radps: 100.0             # servo natural frequency
zeta: 0.75                  # servo damping ratio
position_limit_deg: 25.0    # |servo position| limit
rate_limit_degps: 120.0     # |servo rate| limit
bias_deg: 0.3               # surface = servo position + bias; the position sensor does not see it (paper Sec.
                            # 4)
