#pragma once
// Shared fixtures of the core unit tests.
#include "fcs/core/airframe.hpp"

namespace fcs::test {

/// The unscaled UMN Ultra Stick 25e ("Thor"): reference_aircraft of
/// /work/shared/spec/airframe.json, the same (unscaled) aero derivatives, the
/// aero reference point 4.5 mm aft of the CG and ISA density at 100 m, i.e.
/// UMN's ValidatedDynamics.txt set-up.
inline AirframeConfig ultraStick25eUnscaled() {
  AirframeConfig c;
  c.b_m = 1.27;
  c.cbar_m = 0.25;
  c.S_m2 = 0.3097;
  c.mass_kg = 1.959;
  c.Ixx_kgm2 = 0.07151;
  c.Iyy_kgm2 = 0.08636;
  c.Izz_kgm2 = 0.15364;
  c.Ixz_kgm2 = 0.014;
  c.rho_kgm3 = 1.2133;  // ISA at 100 m
  c.aero_ref_x_m = -0.0045;
  return c;
}

}  // namespace fcs::test
