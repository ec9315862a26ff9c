// airframe.yaml: geometry, mass, inertia, atmosphere and aerodynamics (fcs::AirframeConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl airframeParams(const ClosedLoopConfig& d) {
  const AirframeConfig& a = d.plant.airframe;
  const Range kCoef = closed(-100, 100);
  const Range kDrag = closed(0, 10);    // a drag term never lowers the drag
  const std::string kPerRad = "1/rad";  // per rad of angle, surface deflection or normalised rate
  return {"airframe",
          "reference airframe (UMN Ultra Stick 25e scaled to the paper's span): SI units, aero derivatives "
          "nondimensional, p, q, r normalised by b/2V, cbar/2V, b/2V",
          {
              number("geometry.b_m", "m", leftOpen(0, 100), a.b_m, "wing span (airframe.md \"Geometry, mass, inertia\"; paper Table A1)"),
              number("geometry.S_m2", "m^2", leftOpen(0, 1000), a.S_m2, "wing reference area (paper Table A1)"),
              number("geometry.cbar_m", "m", leftOpen(0, 100), a.cbar_m, "mean aerodynamic chord (paper Table A1)"),
              number("mass_kg", "kg", leftOpen(0, 1000), a.mass_kg, "total mass (paper Table A1)"),
              number("inertia.Ixx_kgm2", "kg m^2", leftOpen(0, 1e4), a.Ixx_kgm2, "roll inertia: UMN 0.07151 scaled by mass and b^2 (airframe.md)"),
              number("inertia.Iyy_kgm2", "kg m^2", leftOpen(0, 1e4), a.Iyy_kgm2, "pitch inertia: UMN 0.08636 scaled by mass and cbar^2"),
              number("inertia.Izz_kgm2", "kg m^2", leftOpen(0, 1e4), a.Izz_kgm2, "yaw inertia: UMN 0.15364 scaled by mass and b^2"),
              number("inertia.Ixz_kgm2", "kg m^2", closed(-1e4, 1e4), a.Ixz_kgm2,
                     "roll-yaw product of inertia (UMN 0.014 scaled by mass and b^2); J = [[Ixx,0,-Ixz],[0,Iyy,0],[-Ixz,0,Izz]] positive definite: "
                     "Ixz^2 < Ixx*Izz"),
              number("atmosphere.rho_kgm3", "kg/m^3", leftOpen(0, 2), a.rho_kgm3, "air density, constant (flat earth; control-law.md \"Plant\")"),
              number("atmosphere.g_mps2", "m/s^2", leftOpen(0, 30), a.g_mps2, "gravitational acceleration"),
              number("aero_ref_x_m", "m", closed(-1, 1), a.aero_ref_x_m, "aero reference point on body x from the CG, + forward; 0 for the scaled airframe"),
              number("aero.CL0", "", kCoef, a.aero.CL0, "lift coefficient at alpha = 0"),
              number("aero.CLa", kPerRad, kCoef, a.aero.CLa, "lift slope dCL/dalpha"),
              number("aero.CLq", kPerRad, kCoef, a.aero.CLq, "lift due to pitch rate"),
              number("aero.CLde", kPerRad, kCoef, a.aero.CLde, "lift due to elevator"),
              number("aero.CD_vis", "", kDrag, a.aero.CD_vis, "drag polar: parasitic (viscous) drag"),
              number("aero.oswald_e", "", leftOpen(0, 1), a.aero.oswald_e, "drag polar: Oswald efficiency, in (0, 1]"),
              number("aero.CL_minD", "", kCoef, a.aero.CL_minD, "drag polar: lift coefficient of minimum drag"),
              number("aero.CDde", kPerRad, kDrag, a.aero.CDde, "drag due to |elevator|"),
              number("aero.CDda", kPerRad, kDrag, a.aero.CDda, "drag due to |aileron|"),
              number("aero.CDdr", kPerRad, kDrag, a.aero.CDdr, "drag due to |rudder|"),
              number("aero.CYb", kPerRad, kCoef, a.aero.CYb, "side force due to sideslip"),
              number("aero.CYp", kPerRad, kCoef, a.aero.CYp, "side force due to roll rate"),
              number("aero.CYr", kPerRad, kCoef, a.aero.CYr, "side force due to yaw rate"),
              number("aero.CYda", kPerRad, kCoef, a.aero.CYda, "side force due to aileron"),
              number("aero.CYdr", kPerRad, kCoef, a.aero.CYdr, "side force due to rudder"),
              number("aero.Clb", kPerRad, kCoef, a.aero.Clb, "roll moment due to sideslip (dihedral effect)"),
              number("aero.Clp", kPerRad, kCoef, a.aero.Clp, "roll damping"),
              number("aero.Clr", kPerRad, kCoef, a.aero.Clr, "roll moment due to yaw rate"),
              number("aero.Clda", kPerRad, kCoef, a.aero.Clda, "roll moment due to aileron (per-surface source terms combined)"),
              number("aero.Cldr", kPerRad, kCoef, a.aero.Cldr, "roll moment due to rudder"),
              number("aero.Cm0", "", kCoef, a.aero.Cm0, "pitch moment at alpha = 0"),
              number("aero.Cma", kPerRad, kCoef, a.aero.Cma, "pitch stiffness dCm/dalpha"),
              number("aero.Cmq", kPerRad, kCoef, a.aero.Cmq, "pitch damping"),
              number("aero.Cmde", kPerRad, kCoef, a.aero.Cmde,
                     "pitch moment due to elevator (trailing edge down pitches nose down)"),
              number("aero.Cnb", kPerRad, kCoef, a.aero.Cnb, "yaw stiffness (weathercock)"),
              number("aero.Cnp", kPerRad, kCoef, a.aero.Cnp, "yaw moment due to roll rate"),
              number("aero.Cnr", kPerRad, kCoef, a.aero.Cnr, "yaw damping"),
              number("aero.Cnda", kPerRad, kCoef, a.aero.Cnda, "yaw moment due to aileron (adverse yaw)"),
              number("aero.Cndr", kPerRad, kCoef, a.aero.Cndr,
                     "yaw moment due to rudder (trailing edge left yaws nose left)"),
          },
          {},
          {"Loaded into fcs::AirframeConfig (spec/airframe.md). SI units."},
          {
              {"inertia", {"Body axes about the CG."}},
              {"aero",
               {"Nondimensional aerodynamic derivatives, per rad; p, q, r normalised by b/2V, cbar/2V, b/2V",
                "(airframe.md \"Aerodynamic model\": UASLab/OpenFlight US25e_flight_v1, unchanged by scaling).",
                "aero_ref_x_m = -0.0045 reproduces UMN's set-up (airframe.md \"Check of the equations of motion\")."}},
          }};
}

}  // namespace fcs::config
