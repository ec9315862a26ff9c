# Generated from nodes/config/src/params/airframe.cpp by fcs_params_doc --config-dir (docs/parameters.md); do not edit.
# Reference airframe (UMN Ultra Stick 25e scaled to the paper's span): SI units, aero derivatives
# nondimensional, p, q, r normalised by b/2V, cbar/2V, b/2V.
# Loaded into fcs::AirframeConfig (spec/airframe.md). SI units.
geometry:
  b_m: 3.1                  # wing span (airframe.md "Geometry, mass, inertia"; paper Table A1)
  S_m2: 1.8                 # wing reference area (paper Table A1)
  cbar_m: 0.58              # mean aerodynamic chord (paper Table A1)
mass_kg: 28.0               # total mass (paper Table A1)
# Body axes about the CG.
inertia:
  Ixx_kgm2: 6.0898          # roll inertia: UMN 0.07151 scaled by mass and b^2 (airframe.md)
  Iyy_kgm2: 6.6437          # pitch inertia: UMN 0.08636 scaled by mass and cbar^2
  Izz_kgm2: 13.0841         # yaw inertia: UMN 0.15364 scaled by mass and b^2
  Ixz_kgm2: 1.1923          # roll-yaw product of inertia (UMN 0.014 scaled by mass and b^2); J =
                            # [[Ixx,0,-Ixz],[0,Iyy,0],[-Ixz,0,Izz]] positive definite: Ixz^2 < Ixx*Izz
atmosphere:
  rho_kgm3: 1.225           # air density, constant (flat earth; control-law.md "Plant")
  g_mps2: 9.81              # gravitational acceleration
aero_ref_x_m: 0.0           # aero reference point on body x from the CG, + forward; 0 for the scaled airframe
# Nondimensional aerodynamic derivatives, per rad; p, q, r normalised by b/2V, cbar/2V, b/2V
# (airframe.md "Aerodynamic model": UASLab/OpenFlight US25e_flight_v1, unchanged by scaling).
# aero_ref_x_m = -0.0045 reproduces UMN's set-up (airframe.md "Check of the equations of motion").
aero:
  CL0: 0.1086               # lift coefficient at alpha = 0
  CLa: 4.58                 # lift slope dCL/dalpha
  CLq: 6.1639               # lift due to pitch rate
  CLde: 0.0983              # lift due to elevator
  CD_vis: 0.0434            # drag polar: parasitic (viscous) drag
  oswald_e: 0.75            # drag polar: Oswald efficiency, in (0, 1]
  CL_minD: 0.23             # drag polar: lift coefficient of minimum drag
  CDde: 0.0135              # drag due to |elevator|
  CDda: 0.0302              # drag due to |aileron|
  CDdr: 0.0303              # drag due to |rudder|
  CYb: -0.4889              # side force due to sideslip
  CYp: -0.0375              # side force due to roll rate
  CYr: 0.15                 # side force due to yaw rate
  CYda: 0.0                 # side force due to aileron
  CYdr: 0.1913              # side force due to rudder
  Clb: -0.0545              # roll moment due to sideslip (dihedral effect)
  Clp: -0.4496              # roll damping
  Clr: 0.1086               # roll moment due to yaw rate
  Clda: 0.1646              # roll moment due to aileron (per-surface source terms combined)
  Cldr: 0.0115              # roll moment due to rudder
  Cm0: -0.0278              # pitch moment at alpha = 0
  Cma: -0.723               # pitch stiffness dCm/dalpha
  Cmq: -13.5664             # pitch damping
  Cmde: -0.8488             # pitch moment due to elevator (trailing edge down pitches nose down)
  Cnb: 0.0723               # yaw stiffness (weathercock)
  Cnp: 0.118                # yaw moment due to roll rate
  Cnr: -0.1833              # yaw damping
  Cnda: -0.0574             # yaw moment due to aileron (adverse yaw)
  Cndr: -0.1811             # yaw moment due to rudder (trailing edge left yaws nose left)
