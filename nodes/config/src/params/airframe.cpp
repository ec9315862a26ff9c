// airframe.yaml: geometry, mass, inertia, atmosphere and aerodynamics (fcs::AirframeConfig).
#include "declare.hpp"

namespace fcs::config {

FileDecl airframeParams() {
  const Range kCoef = closed(-100, 100);
  const Range kDrag = closed(0, 10);    // a drag term never lowers the drag
  const std::string kPerRad = "1/rad";  // per rad of angle, surface deflection or normalised rate
  return {"airframe",
          "reference airframe (UMN Ultra Stick 25e scaled to the paper's span): SI units, aero derivatives "
          "nondimensional, p, q, r normalised by b/2V, cbar/2V, b/2V",
          {
              number("geometry.b_m", "m", leftOpen(0, 100), "3.1", "wing span"),
              number("geometry.S_m2", "m^2", leftOpen(0, 1000), "1.8", "wing reference area"),
              number("geometry.cbar_m", "m", leftOpen(0, 100), "0.58", "mean aerodynamic chord"),
              number("mass_kg", "kg", leftOpen(0, 1000), "28.0", "total mass"),
              number("inertia.Ixx_kgm2", "kg m^2", leftOpen(0, 1e4), "6.0898", "roll inertia about the CG"),
              number("inertia.Iyy_kgm2", "kg m^2", leftOpen(0, 1e4), "6.6437", "pitch inertia about the CG"),
              number("inertia.Izz_kgm2", "kg m^2", leftOpen(0, 1e4), "13.0841", "yaw inertia about the CG"),
              number("inertia.Ixz_kgm2", "kg m^2", closed(-1e4, 1e4), "1.1923",
                     "roll-yaw product of inertia; J = [[Ixx,0,-Ixz],[0,Iyy,0],[-Ixz,0,Izz]] positive definite: "
                     "Ixz^2 < Ixx*Izz"),
              number("atmosphere.rho_kgm3", "kg/m^3", leftOpen(0, 2), "1.225", "air density, constant"),
              number("atmosphere.g_mps2", "m/s^2", leftOpen(0, 30), "9.81", "gravitational acceleration"),
              number("aero_ref_x_m", "m", closed(-1, 1), "0.0", "aero reference point on body x from the CG, + forward"),
              number("aero.CL0", "", kCoef, "0.1086", "lift coefficient at alpha = 0"),
              number("aero.CLa", kPerRad, kCoef, "4.58", "lift slope dCL/dalpha"),
              number("aero.CLq", kPerRad, kCoef, "6.1639", "lift due to pitch rate"),
              number("aero.CLde", kPerRad, kCoef, "0.0983", "lift due to elevator"),
              number("aero.CD_vis", "", kDrag, "0.0434", "drag polar: parasitic (viscous) drag"),
              number("aero.oswald_e", "", leftOpen(0, 1), "0.75", "drag polar: Oswald efficiency"),
              number("aero.CL_minD", "", kCoef, "0.23", "drag polar: lift coefficient of minimum drag"),
              number("aero.CDde", kPerRad, kDrag, "0.0135", "drag due to |elevator|"),
              number("aero.CDda", kPerRad, kDrag, "0.0302", "drag due to |aileron|"),
              number("aero.CDdr", kPerRad, kDrag, "0.0303", "drag due to |rudder|"),
              number("aero.CYb", kPerRad, kCoef, "-0.4889", "side force due to sideslip"),
              number("aero.CYp", kPerRad, kCoef, "-0.0375", "side force due to roll rate"),
              number("aero.CYr", kPerRad, kCoef, "0.15", "side force due to yaw rate"),
              number("aero.CYda", kPerRad, kCoef, "0.0", "side force due to aileron"),
              number("aero.CYdr", kPerRad, kCoef, "0.1913", "side force due to rudder"),
              number("aero.Clb", kPerRad, kCoef, "-0.0545", "roll moment due to sideslip (dihedral effect)"),
              number("aero.Clp", kPerRad, kCoef, "-0.4496", "roll damping"),
              number("aero.Clr", kPerRad, kCoef, "0.1086", "roll moment due to yaw rate"),
              number("aero.Clda", kPerRad, kCoef, "0.1646", "roll moment due to aileron"),
              number("aero.Cldr", kPerRad, kCoef, "0.0115", "roll moment due to rudder"),
              number("aero.Cm0", "", kCoef, "-0.0278", "pitch moment at alpha = 0"),
              number("aero.Cma", kPerRad, kCoef, "-0.723", "pitch stiffness dCm/dalpha"),
              number("aero.Cmq", kPerRad, kCoef, "-13.5664", "pitch damping"),
              number("aero.Cmde", kPerRad, kCoef, "-0.8488",
                     "pitch moment due to elevator (trailing edge down pitches nose down)"),
              number("aero.Cnb", kPerRad, kCoef, "0.0723", "yaw stiffness (weathercock)"),
              number("aero.Cnp", kPerRad, kCoef, "0.118", "yaw moment due to roll rate"),
              number("aero.Cnr", kPerRad, kCoef, "-0.1833", "yaw damping"),
              number("aero.Cnda", kPerRad, kCoef, "-0.0574", "yaw moment due to aileron (adverse yaw)"),
              number("aero.Cndr", kPerRad, kCoef, "-0.1811",
                     "yaw moment due to rudder (trailing edge left yaws nose left)"),
          }};
}

}  // namespace fcs::config
