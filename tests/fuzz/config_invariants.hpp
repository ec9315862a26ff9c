#pragma once
// What every config loadConfig accepts must satisfy (checked by fuzz_config on
// each success): finite numbers, positive periods and physical sizes, the
// shared sample period, a positive-definite inertia, scenario steps in order.
#include <cmath>
#include <string>

#include "fcs/core/closed_loop.hpp"

namespace fcs::fuzz {

/// The first broken invariant, described ("" if none).
inline std::string brokenInvariant(const ClosedLoopConfig& c) {
  std::string out;
  const auto need = [&out](bool ok, const char* what) {
    if (!ok && out.empty()) out = what;
  };
  const auto finite = [](const auto& m) { return m.allFinite(); };
  const auto positive = [](const auto& m) { return (m.array() > 0).all(); };

  const PlantConfig& p = c.plant;
  need(std::isfinite(p.Ts_s) && p.Ts_s > 0 && p.Ts_s <= 0.1, "sample period not in (0, 0.1] s");
  need(p.substeps >= 1 && p.substeps <= 100, "rk4_substeps not in [1, 100]");
  need(c.ekf.Ts_s == p.Ts_s && c.controller.Ts_s == p.Ts_s, "EKF/controller period differs from the plant's");

  const AirframeConfig& a = p.airframe;
  for (double v : {a.b_m, a.S_m2, a.cbar_m, a.mass_kg, a.Ixx_kgm2, a.Iyy_kgm2, a.Izz_kgm2, a.rho_kgm3, a.g_mps2})
    need(std::isfinite(v) && v > 0, "an airframe size, mass, inertia or atmosphere value not finite and > 0");
  need(std::isfinite(a.Ixz_kgm2) && a.Ixz_kgm2 * a.Ixz_kgm2 < a.Ixx_kgm2 * a.Izz_kgm2, "inertia not positive definite");
  need(std::isfinite(a.aero_ref_x_m), "aero_ref_x_m not finite");
  const AeroCoefficients& k = a.aero;
  for (double v : {k.CL0, k.CLa,  k.CLq,  k.CLde, k.CD_vis, k.oswald_e, k.CL_minD, k.CDde, k.CDda, k.CDdr,
                   k.CYb, k.CYp,  k.CYr,  k.CYda, k.CYdr,   k.Clb,      k.Clp,     k.Clr,  k.Clda, k.Cldr,
                   k.Cm0, k.Cma,  k.Cmq,  k.Cmde, k.Cnb,    k.Cnp,      k.Cnr,     k.Cnda, k.Cndr})
    need(std::isfinite(v), "an aero coefficient not finite");
  need(k.oswald_e > 0, "oswald_e not > 0");
  for (double v : {p.scale.CL, p.scale.CD, p.scale.CY, p.scale.Cl, p.scale.Cm, p.scale.Cn})
    need(std::isfinite(v) && v > 0, "an uncertainty scale (1 + F) not finite and > 0");
  need(finite(p.disturbance.d1_radps), "disturbance not finite");

  const ActuatorConfig& s = p.actuator;
  for (double v : {s.wn_radps, s.zeta, s.position_limit_rad, s.rate_limit_radps})
    need(std::isfinite(v) && v > 0, "an actuator value not finite and > 0");
  need(std::isfinite(s.bias_rad), "actuator bias not finite");

  const NoiseConfig& n = c.noise;
  need(std::isfinite(n.switch_on_s) && n.switch_on_s >= 0, "noise switch_on_s not finite and >= 0");
  need(finite(n.sigma) && (n.sigma.array() >= 0).all(), "a noise sigma not finite and >= 0");
  need(finite(n.bias), "a noise bias not finite");
  need(n.delay_samples >= 0 && n.delay_samples <= NoiseInjector::kMaxDelay, "delay_samples out of [0, kMaxDelay]");

  const EkfConfig& e = c.ekf;
  need(finite(e.sigma_meas) && positive(e.sigma_meas), "an EKF sigma not finite and > 0");
  need(std::isfinite(e.qx_factor) && e.qx_factor >= 0, "qx_factor not finite and >= 0");
  need(std::isfinite(e.qu_sigma_rad) && e.qu_sigma_rad >= 0, "qu_sigma not finite and >= 0");

  const DtibsConfig& d = c.controller;
  need(d.c1 > 0 && d.c1 < 1 && d.c2 > 0 && d.c2 < 1, "c1 or c2 not in (0, 1)");
  need(finite(d.g2bar) && (d.g2bar.array() != 0).all(), "g2bar not finite and nonzero");
  for (const CommandFilterConfig* f : {&d.filter1, &d.filter2}) {
    need(std::isfinite(f->wn_radps) && f->wn_radps > 0 && std::isfinite(f->zeta) && f->zeta > 0,
         "a command filter wn or zeta not finite and > 0");
    need(finite(f->magnitude_limit) && positive(f->magnitude_limit) && finite(f->rate_limit) &&
             positive(f->rate_limit) && finite(f->accel_limit) && positive(f->accel_limit),
         "a command filter limit not finite and > 0 (.inf must become the finite 'unlimited')");
  }
  need(finite(d.lambda1) && finite(d.lambda2) && (d.lambda1.array() >= 0).all() && (d.lambda2.array() >= 0).all(),
       "lambda not finite and >= 0");
  need(finite(d.zeta1_limit_rad) && positive(d.zeta1_limit_rad) && finite(d.zeta2_limit_radps) &&
           positive(d.zeta2_limit_radps),
       "a robust-term limit not finite and > 0");
  need(d.fil_gain >= 0 && d.fil_gain <= 1 && d.fil_alpha > 0 && d.fil_alpha <= 1, "fil gain/alpha out of range");
  need(std::isfinite(d.surface_limit_rad) && d.surface_limit_rad > 0, "surface limit not finite and > 0");

  const ScenarioConfig& sc = c.scenario;
  need(std::isfinite(sc.duration_s) && sc.duration_s > 0, "scenario duration not finite and > 0");
  need(std::isfinite(sc.trim.V_mps) && sc.trim.V_mps > 0 && std::isfinite(sc.trim.h_m), "trim V or h invalid");
  need(sc.n_steps >= 0 && sc.n_steps <= ScenarioConfig::kMaxSteps, "step count out of [0, kMaxSteps]");
  for (int i = 0; out.empty() && i < sc.n_steps && i < ScenarioConfig::kMaxSteps; ++i) {
    const ReferenceStep& st = sc.steps[static_cast<std::size_t>(i)];
    need(st.t_s >= 0 && st.t_s <= sc.duration_s, "a step time outside [0, duration]");
    need(st.channel >= 0 && st.channel < 3, "a step channel outside phi/alpha/beta");
    need(std::isfinite(st.delta_rad), "a step delta not finite");
  }
  need(scenarioSteps(c) >= 1, "the scenario has no sample");
  return out;
}

}  // namespace fcs::fuzz
