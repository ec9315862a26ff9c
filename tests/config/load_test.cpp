// fcs::config: the shipped YAML equals the core defaults, and every kind of
// bad input throws ConfigError naming the file, the key and what is allowed.
#include "fcs/config/load.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "config_copy.hpp"

namespace {

using fcs::config::ConfigError;
using fcs::config::loadConfig;

const std::vector<std::string> kFiles = {"airframe.yaml", "actuators.yaml", "plant.yaml",          "noise.yaml",
                                         "ekf.yaml",      "controller.yaml", "failsafe.yaml", "scenarios/paper.yaml"};

// A new field in a core config struct must reach the YAML, the loader and the
// field-by-field comparison below; these sizes make that impossible to miss.
static_assert(sizeof(fcs::AeroCoefficients) == 29 * sizeof(double), "AeroCoefficients changed");
static_assert(sizeof(fcs::AirframeConfig) == 40 * sizeof(double), "AirframeConfig changed");
static_assert(sizeof(fcs::AeroScale) == 6 * sizeof(double), "AeroScale changed");
static_assert(sizeof(fcs::ActuatorConfig) == 5 * sizeof(double), "ActuatorConfig changed");
static_assert(sizeof(fcs::PlantConfig) == 448, "PlantConfig changed");
static_assert(sizeof(fcs::NoiseConfig) == 688, "NoiseConfig changed");
static_assert(sizeof(fcs::SensorFault) == 56, "SensorFault changed");
static_assert(sizeof(fcs::EkfConfig) == 160, "EkfConfig changed");
static_assert(sizeof(fcs::ValidationConfig) == 12 * sizeof(double), "ValidationConfig changed");
static_assert(sizeof(fcs::FdiConfig) == 12 * sizeof(double), "FdiConfig changed");
static_assert(sizeof(fcs::FailsafeConfig) == 7 * sizeof(double) + sizeof(fcs::FdiConfig), "FailsafeConfig changed");
static_assert(sizeof(fcs::CommandFilterConfig) == 11 * sizeof(double), "CommandFilterConfig changed");
static_assert(sizeof(fcs::DtibsConfig) == 43 * sizeof(double), "DtibsConfig changed");
static_assert(sizeof(fcs::ScenarioConfig) == 800, "ScenarioConfig changed");
static_assert(sizeof(fcs::ClosedLoopConfig) == 2696, "ClosedLoopConfig changed");

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::pair<std::string, std::string> splitLast(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return {"", path};
  return {path.substr(0, dot), path.substr(dot + 1)};
}

/// Key paths of every map entry (maps_only: of every map, "" for the root).
void collect(const YAML::Node& n, const std::string& path, bool maps_only, std::vector<std::string>& out) {
  if (n.IsMap()) {
    if (maps_only) out.push_back(path);
    for (const auto& kv : n) {
      const std::string child = path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar();
      if (!maps_only) out.push_back(child);
      collect(kv.second, child, maps_only, out);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      collect(n[i], path + "[" + std::to_string(i) + "]", maps_only, out);
  }
}

ConfigError loadError(const fs::path& dir, const std::string& scenario = "paper") {
  try {
    loadConfig(dir, scenario);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "loadConfig did not throw";
  return ConfigError("", "", "");
}

void expectRad(double actual, double expected, const std::string& what) {
  EXPECT_NEAR(actual, expected, 1e-12 * std::abs(expected)) << what;
}
template <class A, class B>
void expectRad(const Eigen::MatrixBase<A>& actual, const Eigen::MatrixBase<B>& expected, const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (Eigen::Index i = 0; i < actual.size(); ++i) expectRad(actual[i], expected[i], what + "[" + std::to_string(i) + "]");
}
template <class A, class B>
void expectExact(const Eigen::MatrixBase<A>& actual, const Eigen::MatrixBase<B>& expected, const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (Eigen::Index i = 0; i < actual.size(); ++i) EXPECT_EQ(actual[i], expected[i]) << what << "[" << i << "]";
}

void expectSameScenario(const fcs::ScenarioConfig& actual, const fcs::ScenarioConfig& expected) {
  EXPECT_EQ(actual.duration_s, expected.duration_s);
  EXPECT_EQ(actual.trim.V_mps, expected.trim.V_mps);
  EXPECT_EQ(actual.trim.h_m, expected.trim.h_m);
  ASSERT_EQ(actual.n_steps, expected.n_steps);
  for (std::size_t i = 0; i < static_cast<std::size_t>(expected.n_steps); ++i) {
    EXPECT_EQ(actual.steps[i].t_s, expected.steps[i].t_s) << "step " << i;
    EXPECT_EQ(actual.steps[i].channel, expected.steps[i].channel) << "step " << i;
    expectRad(actual.steps[i].delta_rad, expected.steps[i].delta_rad, "step " + std::to_string(i));
  }
}

TEST(ConfigLoader, ShippedConfigEqualsSpecDefaults) {
  const fcs::ClosedLoopConfig c = loadConfig(kShipped);
  const fcs::ClosedLoopConfig d;  // the spec defaults

  const fcs::AirframeConfig &a = c.plant.airframe, &da = d.plant.airframe;
  EXPECT_EQ(a.b_m, da.b_m);
  EXPECT_EQ(a.S_m2, da.S_m2);
  EXPECT_EQ(a.cbar_m, da.cbar_m);
  EXPECT_EQ(a.mass_kg, da.mass_kg);
  EXPECT_EQ(a.Ixx_kgm2, da.Ixx_kgm2);
  EXPECT_EQ(a.Iyy_kgm2, da.Iyy_kgm2);
  EXPECT_EQ(a.Izz_kgm2, da.Izz_kgm2);
  EXPECT_EQ(a.Ixz_kgm2, da.Ixz_kgm2);
  EXPECT_EQ(a.rho_kgm3, da.rho_kgm3);
  EXPECT_EQ(a.g_mps2, da.g_mps2);
  EXPECT_EQ(a.aero_ref_x_m, da.aero_ref_x_m);
  const fcs::AeroCoefficients &k = a.aero, &dk = da.aero;
  EXPECT_EQ(k.CL0, dk.CL0);
  EXPECT_EQ(k.CLa, dk.CLa);
  EXPECT_EQ(k.CLq, dk.CLq);
  EXPECT_EQ(k.CLde, dk.CLde);
  EXPECT_EQ(k.CD_vis, dk.CD_vis);
  EXPECT_EQ(k.oswald_e, dk.oswald_e);
  EXPECT_EQ(k.CL_minD, dk.CL_minD);
  EXPECT_EQ(k.CDde, dk.CDde);
  EXPECT_EQ(k.CDda, dk.CDda);
  EXPECT_EQ(k.CDdr, dk.CDdr);
  EXPECT_EQ(k.CYb, dk.CYb);
  EXPECT_EQ(k.CYp, dk.CYp);
  EXPECT_EQ(k.CYr, dk.CYr);
  EXPECT_EQ(k.CYda, dk.CYda);
  EXPECT_EQ(k.CYdr, dk.CYdr);
  EXPECT_EQ(k.Clb, dk.Clb);
  EXPECT_EQ(k.Clp, dk.Clp);
  EXPECT_EQ(k.Clr, dk.Clr);
  EXPECT_EQ(k.Clda, dk.Clda);
  EXPECT_EQ(k.Cldr, dk.Cldr);
  EXPECT_EQ(k.Cm0, dk.Cm0);
  EXPECT_EQ(k.Cma, dk.Cma);
  EXPECT_EQ(k.Cmq, dk.Cmq);
  EXPECT_EQ(k.Cmde, dk.Cmde);
  EXPECT_EQ(k.Cnb, dk.Cnb);
  EXPECT_EQ(k.Cnp, dk.Cnp);
  EXPECT_EQ(k.Cnr, dk.Cnr);
  EXPECT_EQ(k.Cnda, dk.Cnda);
  EXPECT_EQ(k.Cndr, dk.Cndr);

  EXPECT_EQ(c.plant.scale.CL, d.plant.scale.CL);
  EXPECT_EQ(c.plant.scale.CD, d.plant.scale.CD);
  EXPECT_EQ(c.plant.scale.CY, d.plant.scale.CY);
  EXPECT_EQ(c.plant.scale.Cl, d.plant.scale.Cl);
  EXPECT_EQ(c.plant.scale.Cm, d.plant.scale.Cm);
  EXPECT_EQ(c.plant.scale.Cn, d.plant.scale.Cn);
  EXPECT_EQ(c.plant.actuator.wn_radps, d.plant.actuator.wn_radps);
  EXPECT_EQ(c.plant.actuator.zeta, d.plant.actuator.zeta);
  expectRad(c.plant.actuator.position_limit_rad, d.plant.actuator.position_limit_rad, "position_limit");
  expectRad(c.plant.actuator.rate_limit_radps, d.plant.actuator.rate_limit_radps, "rate_limit");
  expectRad(c.plant.actuator.bias_rad, d.plant.actuator.bias_rad, "bias");
  expectExact(c.plant.disturbance.d1_radps, d.plant.disturbance.d1_radps, "d1");
  EXPECT_EQ(c.plant.Ts_s, d.plant.Ts_s);
  EXPECT_EQ(c.plant.substeps, d.plant.substeps);

  EXPECT_EQ(c.noise.switch_on_s, d.noise.switch_on_s);
  for (int i = 0; i < fcs::ch::kCount; ++i) {
    const bool si = i == fcs::ch::kV || i == fcs::ch::kH;  // m/s and m: not converted
    if (si) {
      EXPECT_EQ(c.noise.sigma[i], d.noise.sigma[i]) << "sigma " << i;
      EXPECT_EQ(c.noise.bias[i], d.noise.bias[i]) << "bias " << i;
    } else {
      expectRad(c.noise.sigma[i], d.noise.sigma[i], "sigma " + std::to_string(i));
      expectRad(c.noise.bias[i], d.noise.bias[i], "bias " + std::to_string(i));
    }
  }
  EXPECT_EQ(c.noise.delay_samples, d.noise.delay_samples);
  EXPECT_EQ(c.noise.seed, d.noise.seed);
  EXPECT_EQ(c.noise.faults.count(), 0);

  EXPECT_EQ(c.ekf.Ts_s, d.ekf.Ts_s);
  expectRad(c.ekf.sigma_meas, d.ekf.sigma_meas, "sigma_meas");
  EXPECT_EQ(c.ekf.qx_factor, d.ekf.qx_factor);
  expectRad(c.ekf.qu_sigma_rad, d.ekf.qu_sigma_rad, "qu_sigma");
  EXPECT_EQ(c.ekf.joseph_form, d.ekf.joseph_form);
  EXPECT_EQ(c.ekf.nis_gate, d.ekf.nis_gate);
  EXPECT_EQ(c.ekf.nis_reset_after, d.ekf.nis_reset_after);
  EXPECT_EQ(c.ekf.max_predict_s, d.ekf.max_predict_s);
  EXPECT_EQ(c.ekf.augment, d.ekf.augment);
  EXPECT_EQ(c.ekf.bias_qx_factor, d.ekf.bias_qx_factor);
  expectRad(c.ekf.sigma_attitude_rad, d.ekf.sigma_attitude_rad, "sigma_attitude");
  EXPECT_EQ(c.ekf.sigma_h_m, d.ekf.sigma_h_m);
  expectRad(c.ekf.model_error_walk_radps, d.ekf.model_error_walk_radps, "model_error_walk_radps");
  expectRad(c.ekf.model_error_walk_radps2, d.ekf.model_error_walk_radps2, "model_error_walk_radps2");
  expectRad(c.ekf.bias_walk, d.ekf.bias_walk, "bias_walk");
  expectRad(c.ekf.bias_sigma0, d.ekf.bias_sigma0, "bias_sigma0");

  const fcs::ValidationConfig &v = c.validation, &dv = d.validation;
  expectRad(v.alpha_beta_max_rad, dv.alpha_beta_max_rad, "alpha_beta_max");
  EXPECT_EQ(v.rate_max_radps, dv.rate_max_radps);
  expectRad(v.phi_max_rad, dv.phi_max_rad, "phi_max");
  expectRad(v.theta_max_rad, dv.theta_max_rad, "theta_max");
  EXPECT_EQ(v.V_min_mps, dv.V_min_mps);
  EXPECT_EQ(v.V_max_mps, dv.V_max_mps);
  EXPECT_EQ(v.h_min_m, dv.h_min_m);
  EXPECT_EQ(v.h_max_m, dv.h_max_m);
  expectRad(v.surface_max_rad, dv.surface_max_rad, "surface_max");
  EXPECT_EQ(v.thrust_max_N, dv.thrust_max_N);
  EXPECT_EQ(v.max_future_s, dv.max_future_s);
  EXPECT_EQ(v.max_age_s, dv.max_age_s);
  const fcs::FailsafeConfig &f = c.failsafe, &df = d.failsafe;
  EXPECT_EQ(f.measurement_max_age_s, df.measurement_max_age_s);
  EXPECT_EQ(f.estimate_max_age_s, df.estimate_max_age_s);
  EXPECT_EQ(f.reference_max_age_s, df.reference_max_age_s);
  EXPECT_EQ(f.command_max_age_s, df.command_max_age_s);
  EXPECT_EQ(f.recover_s, df.recover_s);
  EXPECT_EQ(f.hold_s, df.hold_s);
  expectRad(f.ramp_rate_radps, df.ramp_rate_radps, "ramp_rate");
  const fcs::FdiConfig &g = f.fdi, &dg = df.fdi;
  EXPECT_EQ(g.enabled, dg.enabled);
  EXPECT_EQ(g.cusum_slack, dg.cusum_slack);
  EXPECT_EQ(g.cusum_threshold, dg.cusum_threshold);
  EXPECT_EQ(g.chi2_window_s, dg.chi2_window_s);
  EXPECT_EQ(g.chi2_threshold, dg.chi2_threshold);
  EXPECT_EQ(g.clip_sigma, dg.clip_sigma);
  EXPECT_EQ(g.stuck_samples, dg.stuck_samples);
  EXPECT_EQ(g.stuck_live_fraction, dg.stuck_live_fraction);
  EXPECT_EQ(g.delay_window_s, dg.delay_window_s);
  EXPECT_EQ(g.delay_threshold, dg.delay_threshold);
  EXPECT_EQ(g.recover_s, dg.recover_s);
  EXPECT_EQ(g.recover_fraction, dg.recover_fraction);

  const fcs::DtibsConfig &t = c.controller, &dt = d.controller;
  EXPECT_EQ(t.Ts_s, dt.Ts_s);
  EXPECT_EQ(t.c1, dt.c1);
  EXPECT_EQ(t.c2, dt.c2);
  expectExact(t.lambda1, dt.lambda1, "lambda1");
  expectExact(t.lambda2, dt.lambda2, "lambda2");
  expectExact(t.g2bar, dt.g2bar, "g2bar");
  EXPECT_EQ(t.filter1.wn_radps, dt.filter1.wn_radps);
  EXPECT_EQ(t.filter1.zeta, dt.filter1.zeta);
  expectRad(t.filter1.magnitude_limit, dt.filter1.magnitude_limit, "filter1.magnitude_limit");
  expectRad(t.filter1.rate_limit, dt.filter1.rate_limit, "filter1.rate_limit");
  expectRad(t.filter1.accel_limit, dt.filter1.accel_limit, "filter1.accel_limit");
  EXPECT_EQ(t.filter2.wn_radps, dt.filter2.wn_radps);
  EXPECT_EQ(t.filter2.zeta, dt.filter2.zeta);
  expectRad(t.filter2.magnitude_limit, dt.filter2.magnitude_limit, "filter2.magnitude_limit");
  expectRad(t.filter2.rate_limit, dt.filter2.rate_limit, "filter2.rate_limit");
  expectRad(t.filter2.accel_limit, dt.filter2.accel_limit, "filter2.accel_limit");
  expectExact(t.zeta1_limit_rad, dt.zeta1_limit_rad, "zeta1_limit");
  expectExact(t.zeta2_limit_radps, dt.zeta2_limit_radps, "zeta2_limit");
  EXPECT_EQ(t.fil_gain, dt.fil_gain);
  EXPECT_EQ(t.fil_alpha, dt.fil_alpha);
  expectRad(t.surface_limit_rad, dt.surface_limit_rad, "surface_limit");

  expectSameScenario(c.scenario, d.scenario);
  EXPECT_EQ(c.feed, d.feed);
}

TEST(ConfigLoader, PaperScenarioFileEqualsBuiltIn) {
  const fcs::ScenarioConfig s = fcs::config::loadScenario(kShipped / "scenarios/paper.yaml");
  expectSameScenario(s, fcs::paperScenario());
  EXPECT_EQ(s.duration_s, 60.0);
  EXPECT_EQ(s.trim.V_mps, 22.0);
  EXPECT_EQ(s.trim.h_m, 100.0);
}

TEST(ConfigLoader, StepAndDoubletScenarioFilesEqualBuiltIns) {
  using fcs::deg2rad;
  expectSameScenario(fcs::config::loadScenario(kShipped / "scenarios/roll_step.yaml"),
                     fcs::stepScenario(fcs::att::kPhi, 2.0, deg2rad(20.0), 10.0));
  expectSameScenario(fcs::config::loadScenario(kShipped / "scenarios/alpha_doublet.yaml"),
                     fcs::doubletScenario(fcs::att::kAlpha, 3.0, deg2rad(2.0), 2.0, 12.0));
  EXPECT_EQ(loadConfig(kShipped, "roll_step").scenario.duration_s, 10.0);
}

TEST(ConfigLoader, AvailableScenariosAreTheShippedFiles) {
  EXPECT_EQ(fcs::config::availableScenarios(kShipped),
            (std::vector<std::string>{"alpha_doublet", "paper", "roll_step"}));
}

TEST(ConfigLoader, SamplePeriodIsCopiedToEkfAndController) {
  ConfigCopy copy;
  copy.replace("plant.yaml", "sample_period_s: 0.005", "sample_period_s: 0.01");
  const fcs::ClosedLoopConfig c = loadConfig(copy.dir());
  EXPECT_EQ(c.plant.Ts_s, 0.01);
  EXPECT_EQ(c.ekf.Ts_s, 0.01);
  EXPECT_EQ(c.controller.Ts_s, 0.01);
}

TEST(ConfigLoader, UncertaintyFIsScaleMinusOne) {
  ConfigCopy copy;
  copy.set("plant.yaml", "uncertainty.Cm", "-0.3");
  const fcs::ClosedLoopConfig c = loadConfig(copy.dir());
  EXPECT_DOUBLE_EQ(c.plant.scale.Cm, 0.7);
  EXPECT_DOUBLE_EQ(c.plant.scale.CL, 1.3);
}

TEST(ConfigLoader, FeedSelectsControllerInput) {
  ConfigCopy copy;
  copy.replace("controller.yaml", "feed: ekf", "feed: raw");
  EXPECT_EQ(loadConfig(copy.dir()).feed, fcs::ControllerFeed::kRaw);
}

TEST(ConfigLoader, ShippedConfigRunsTheClosedLoop) {
  fcs::ClosedLoop loop(loadConfig(kShipped, "roll_step"));
  EXPECT_TRUE(loop.trim().converged);
  EXPECT_EQ(loop.totalSteps(), 2000);
  for (int i = 0; i < 10; ++i) loop.step();
  EXPECT_TRUE(loop.config().controller.filter2.magnitude_limit.allFinite());
}

TEST(ConfigLoader, MissingKeyNamesFileAndKey) {
  ConfigCopy copy;
  YAML::Node doc = YAML::LoadFile(copy.file("controller.yaml"));
  doc["filter1"].remove("wn_radps");
  copy.write("controller.yaml", doc);
  const ConfigError e = loadError(copy.dir());
  EXPECT_EQ(e.file, copy.file("controller.yaml"));
  EXPECT_EQ(e.key, "filter1.wn_radps");
  EXPECT_EQ(e.reason, "missing required key");
  EXPECT_EQ(std::string(e.what()),
            "config error: " + copy.file("controller.yaml") + ": filter1.wn_radps: missing required key");
}

TEST(ConfigLoader, EveryKeyIsRequired) {
  ConfigCopy copy;
  for (const std::string& name : kFiles) {
    const YAML::Node original = YAML::LoadFile((kShipped / name).string());
    std::vector<std::string> keys;
    collect(original, "", false, keys);
    for (const std::string& path : keys) {
      YAML::Node doc = YAML::Clone(original);
      const auto [parent, key] = splitLast(path);
      at(doc, parent).remove(key);
      copy.write(name, doc);
      const ConfigError e = loadError(copy.dir());
      EXPECT_EQ(e.file, copy.file(name)) << path;
      EXPECT_EQ(e.key, path);
      EXPECT_EQ(e.reason, "missing required key") << path;
    }
    copy.restore(name);
  }
}

TEST(ConfigLoader, UnknownKeyListsAllowedKeys) {
  ConfigCopy copy;
  copy.replace("actuators.yaml", "zeta: 0.75", "zeta: 0.75\nwn_rads: 100.0");
  const ConfigError e = loadError(copy.dir());
  EXPECT_EQ(e.file, copy.file("actuators.yaml"));
  EXPECT_EQ(e.key, "wn_rads");
  EXPECT_EQ(e.reason, "unknown key; allowed keys: wn_radps, zeta, position_limit_deg, rate_limit_degps, bias_deg");
}

TEST(ConfigLoader, EveryMapRejectsUnknownKeys) {
  ConfigCopy copy;
  for (const std::string& name : kFiles) {
    const YAML::Node original = YAML::LoadFile((kShipped / name).string());
    std::vector<std::string> maps;
    collect(original, "", true, maps);
    for (const std::string& path : maps) {
      YAML::Node doc = YAML::Clone(original);
      at(doc, path)["bogus_key"] = 1;
      copy.write(name, doc);
      const ConfigError e = loadError(copy.dir());
      EXPECT_EQ(e.file, copy.file(name)) << path;
      EXPECT_EQ(e.key, path.empty() ? "bogus_key" : path + ".bogus_key");
      EXPECT_TRUE(contains(e.reason, "unknown key; allowed keys: ")) << e.what();
      for (const auto& kv : at(YAML::Clone(original), path))
        EXPECT_TRUE(contains(e.reason, kv.first.Scalar())) << e.what() << " lacks " << kv.first.Scalar();
    }
    copy.restore(name);
  }
}

TEST(ConfigLoader, DuplicateKeyIsRejected) {
  ConfigCopy copy;
  copy.replace("ekf.yaml", "qx_factor: 0.02", "qx_factor: 0.02\nqx_factor: 0.5");
  const ConfigError e = loadError(copy.dir());
  EXPECT_EQ(e.key, "qx_factor");
  EXPECT_EQ(e.reason, "duplicate key");
}

TEST(ConfigLoader, WrongTypeSaysExpectedType) {
  struct Case {
    std::string file, path, yaml, key, reason;
  };
  const std::vector<Case> cases = {
      {"controller.yaml", "filter1.wn_radps", "fast", "filter1.wn_radps", "expected a number, got 'fast'"},
      {"controller.yaml", "filter1", "3", "filter1", "expected a map, got '3'"},
      {"controller.yaml", "g2bar_radps2_per_rad", "[60, -30]", "g2bar_radps2_per_rad",
       "expected a sequence of 3 numbers, got a sequence of 2 items"},
      {"controller.yaml", "feed", "[ekf]", "feed", "expected a string, got a sequence of 1 items"},
      {"plant.yaml", "disturbance.d1_radps", "[0.03, x, 0.03]", "disturbance.d1_radps[1]",
       "expected a number, got 'x'"},
      {"plant.yaml", "rk4_substeps", "1.5", "rk4_substeps", "expected an integer, got '1.5'"},
      {"ekf.yaml", "joseph_form", "maybe", "joseph_form", "expected a boolean (true or false), got 'maybe'"},
      {"noise.yaml", "seed", "-1", "seed", "expected a non-negative integer, got '-1'"},
      {"noise.yaml", "sigma.alpha_deg", "~", "sigma.alpha_deg", "expected a number, got nothing"},
      {"scenarios/paper.yaml", "steps", "5", "steps", "expected a sequence of steps, got '5'"},
  };
  for (const Case& c : cases) {
    ConfigCopy copy;
    copy.set(c.file, c.path, c.yaml);
    const ConfigError e = loadError(copy.dir());
    EXPECT_EQ(e.file, copy.file(c.file)) << c.path;
    EXPECT_EQ(e.key, c.key) << c.path;
    EXPECT_EQ(e.reason, c.reason) << c.path;
  }
  ConfigCopy copy;  // a quoted number is a string (the emitter above would drop the quotes)
  copy.replace("controller.yaml", "wn_radps: 8.0", "wn_radps: '8.0'");
  const ConfigError e = loadError(copy.dir());
  EXPECT_EQ(e.key, "filter1.wn_radps");
  EXPECT_EQ(e.reason, "expected a number, got '8.0'");
}

TEST(ConfigLoader, OutOfRangeSaysAllowedRange) {
  {
    ConfigCopy copy;
    copy.set("controller.yaml", "filter1.wn_radps", "-3");
    const ConfigError e = loadError(copy.dir());
    EXPECT_EQ(std::string(e.what()),
              "config error: " + copy.file("controller.yaml") + ": filter1.wn_radps: must be in (0, 1000], got -3");
  }
  struct Case {
    std::string file, path, yaml, reason;
  };
  const std::vector<Case> cases = {
      {"airframe.yaml", "mass_kg", "0", "must be in (0, 1000], got 0"},
      {"airframe.yaml", "aero.oswald_e", "1.2", "must be in (0, 1], got 1.2"},
      {"actuators.yaml", "zeta", "0", "must be in (0, 10], got 0"},
      {"plant.yaml", "sample_period_s", "0.2", "must be in (0, 0.1], got 0.2"},
      {"plant.yaml", "rk4_substeps", "0", "must be in [1, 100], got 0"},
      {"plant.yaml", "uncertainty.CL", "-1", "must be in [-0.9, 2], got -1"},
      {"noise.yaml", "delay_samples", "65", "must be in [0, 64], got 65"},
      {"noise.yaml", "sigma.p_degps", "-5", "must be in [0, 1000], got -5"},
      {"ekf.yaml", "sigma_beta_deg", "0", "must be in (0, 90], got 0"},
      {"controller.yaml", "c1", "1", "must be in (0, 1), got 1"},
      {"controller.yaml", "filter1.magnitude_limit_deg[2]", "0", "must be in (0, inf], got 0"},
      {"controller.yaml", "g2bar_radps2_per_rad[1]", "0", "must be nonzero (the controller inverts g2bar)"},
      {"scenarios/paper.yaml", "steps[2].t_s", "70", "must be in [0, 60], got 70"},
  };
  for (const Case& c : cases) {
    ConfigCopy copy;
    copy.set(c.file, c.path, c.yaml);
    const ConfigError e = loadError(copy.dir());
    EXPECT_EQ(e.file, copy.file(c.file)) << c.path;
    EXPECT_EQ(e.key, c.path);
    EXPECT_EQ(e.reason, c.reason) << c.path;
  }
}

TEST(ConfigLoader, NonFiniteValuesAreRejectedExceptAsNoLimit) {
  for (const std::string value : {".nan", ".inf", "-.inf"}) {
    ConfigCopy copy;
    copy.set("actuators.yaml", "wn_radps", value);
    const ConfigError e = loadError(copy.dir());
    EXPECT_EQ(e.key, "wn_radps");
    EXPECT_TRUE(contains(e.reason, "must be in (0, 1000], got ")) << e.what();
  }
  ConfigCopy copy;
  copy.set("controller.yaml", "filter1.rate_limit_degps", "[.inf, 30, 30]");
  EXPECT_EQ(loadConfig(copy.dir()).controller.filter1.rate_limit[0], fcs::CommandFilterConfig{}.rate_limit[0]);
}

TEST(ConfigLoader, InertiaMustBePositiveDefinite) {
  ConfigCopy copy;
  copy.set("airframe.yaml", "inertia.Ixz_kgm2", "9.0");  // 81 > Ixx Izz = 79.7
  const ConfigError e = loadError(copy.dir());
  EXPECT_EQ(e.key, "inertia.Ixz_kgm2");
  EXPECT_TRUE(contains(e.reason, "positive definite")) << e.what();
}

TEST(ConfigLoader, ScenarioStepLimitsAndChannels) {
  {
    ConfigCopy copy;
    YAML::Node doc = YAML::LoadFile(copy.file("scenarios/paper.yaml"));
    while (doc["steps"].size() <= static_cast<std::size_t>(fcs::ScenarioConfig::kMaxSteps)) doc["steps"].push_back(YAML::Clone(doc["steps"][0]));
    copy.write("scenarios/paper.yaml", doc);
    const ConfigError e = loadError(copy.dir());
    EXPECT_EQ(e.key, "steps");
    EXPECT_EQ(e.reason, "at most 32 steps allowed, got 33");
  }
  {
    ConfigCopy copy;
    copy.set("scenarios/paper.yaml", "steps[1].channel", "roll");
    const ConfigError e = loadError(copy.dir());
    EXPECT_EQ(e.key, "steps[1].channel");
    EXPECT_EQ(e.reason, "must be one of phi, alpha, beta, got 'roll'");
  }
  {
    ConfigCopy copy;
    copy.set("scenarios/paper.yaml", "steps", "[]");
    EXPECT_EQ(loadConfig(copy.dir()).scenario.n_steps, 0);
  }
}

// A run has llround(duration / sample period) samples; a scenario with none, or with
// more than an int64 counts, is rejected (found by the config fuzzer: duration_s 1e-300 loaded).
TEST(ConfigLoader, ScenarioNeedsAtLeastOneSample) {
  ConfigCopy copy;
  const auto write = [&copy](const char* duration_s) {
    YAML::Node doc = YAML::LoadFile((kShipped / "scenarios/paper.yaml").string());
    doc["steps"] = YAML::Load("[]");
    doc["duration_s"] = YAML::Load(duration_s);
    copy.write("scenarios/paper.yaml", doc);
  };
  write("0.0024");  // 0.48 of the 5 ms period
  const ConfigError e = loadError(copy.dir());
  EXPECT_EQ(e.file, copy.file("scenarios/paper.yaml"));
  EXPECT_EQ(e.key, "duration_s");
  EXPECT_TRUE(contains(e.reason, "must make between 1 and 9.2e18 samples")) << e.what();
  write("0.003");  // 0.6 of a period: rounds to one sample
  EXPECT_EQ(fcs::scenarioSteps(loadConfig(copy.dir())), 1);
  // A period so short that the count overflows llround (it returned INT64_MIN).
  copy.restore("scenarios/paper.yaml");
  copy.set("plant.yaml", "sample_period_s", "1e-300");
  EXPECT_EQ(loadError(copy.dir()).key, "duration_s");
}

TEST(ConfigLoader, MalformedYamlGivesLineAndColumn) {
  ConfigCopy copy;
  copy.write("ekf.yaml", "sigma_alpha_deg: 2.0\nsigma_beta_deg: [2.0\nqx_factor: 0.02\n");
  const ConfigError e = loadError(copy.dir());
  EXPECT_EQ(e.file, copy.file("ekf.yaml"));
  EXPECT_EQ(e.key, "");
  EXPECT_TRUE(contains(e.reason, "YAML syntax error at line 3, column ")) << e.what();
  EXPECT_EQ(std::string(e.what()).rfind("config error: " + copy.file("ekf.yaml") + ": YAML syntax error", 0), 0u)
      << e.what();
}

TEST(ConfigLoader, MissingFileNamesFile) {
  ConfigCopy copy;
  fs::remove(copy.dir() / "noise.yaml");
  const ConfigError e = loadError(copy.dir());
  EXPECT_EQ(e.file, copy.file("noise.yaml"));
  EXPECT_EQ(e.key, "");
  EXPECT_TRUE(contains(e.reason, "cannot open file")) << e.what();
}

TEST(ConfigLoader, UnknownScenarioListsAvailable) {
  const ConfigError e = loadError(kShipped, "barrel_roll");
  EXPECT_EQ(e.file, (kShipped / "scenarios" / "barrel_roll.yaml").string());
  EXPECT_EQ(e.reason, "unknown scenario 'barrel_roll'; available: alpha_doublet, paper, roll_step");
  EXPECT_TRUE(contains(loadError(kShipped, "../airframe").reason, "available: alpha_doublet, paper, roll_step"));
}

}  // namespace

TEST(ConfigLoader, NoiseFaultsAreReadInChannelUnits) {
  ConfigCopy copy;
  copy.replace("noise.yaml", "faults: []",
               "faults:\n"
               "  - {kind: dropout, channels: [alpha, q], start_s: 20, end_s: 22, probability: 0.2, burst_samples: 5}\n"
               "  - {kind: spike, channels: [p], start_s: 30, end_s: .inf, probability: 0.01, magnitude: 90}\n"
               "  - {kind: bias, channels: [V], start_s: 5, end_s: 6, magnitude: -3}\n"
               "  - {kind: delay, channels: [beta], start_s: 1, end_s: 2, delay_samples: 10}\n"
               "  - {kind: stuck, channels: [servo_e], start_s: 1, end_s: 2}\n");
  const fcs::ClosedLoopConfig c = loadConfig(copy.dir());
  ASSERT_EQ(c.noise.faults.count(), 5);
  const fcs::SensorFault& d = c.noise.faults.fault[0];
  EXPECT_EQ(d.kind, fcs::FaultKind::kDropout);
  EXPECT_EQ(d.channels, (1u << fcs::ch::kAlpha) | (1u << fcs::ch::kQ));
  EXPECT_EQ(d.burst_samples, 5);
  EXPECT_TRUE(std::isinf(c.noise.faults.fault[1].end_s));
  expectRad(c.noise.faults.fault[1].magnitude, fcs::deg2rad(90), "spike magnitude");
  EXPECT_EQ(c.noise.faults.fault[2].magnitude, -3.0);  // m/s: not converted
  EXPECT_EQ(c.noise.faults.fault[3].delay_samples, 10);
  EXPECT_EQ(c.noise.faults.fault[4].kind, fcs::FaultKind::kStuck);
}

TEST(ConfigLoader, BadNoiseFaultsNameTheFaultAndWhatIsAllowed) {
  struct Case {
    const char* fault;
    const char* key;
    const char* reason_part;
  };
  const Case cases[] = {
      {"{kind: drop, channels: [alpha], start_s: 0, end_s: 1}", "faults[0].kind", "must be one of dropout, stuck"},
      {"{kind: stuck, channels: [gamma], start_s: 0, end_s: 1}", "faults[0].channels[0]", "unknown channel 'gamma'"},
      {"{kind: stuck, channels: [], start_s: 0, end_s: 1}", "faults[0].channels", "non-empty sequence"},
      {"{kind: stuck, channels: [alpha], start_s: 2, end_s: 1}", "faults[0].end_s", "must be in (2, inf]"},
      {"{kind: bias, channels: [alpha, h], start_s: 0, end_s: 1, magnitude: 1}", "faults[0].magnitude",
       "must share a unit"},
      {"{kind: delay, channels: [alpha], start_s: 0, end_s: 1, delay_samples: 64}", "faults[0].delay_samples",
       "must be in [1, 63]"},
      {"{kind: stuck, channels: [alpha], start_s: 0, end_s: 1, magnitude: 3}", "faults[0].magnitude",
       "unknown key"},
      {"{kind: dropout, channels: [alpha], start_s: 0, end_s: 1, probability: 1.5, burst_samples: 1}",
       "faults[0].probability", "must be in [0, 1]"},
  };
  for (const Case& k : cases) {
    ConfigCopy copy;
    copy.replace("noise.yaml", "faults: []", std::string("faults: [") + k.fault + "]");
    const ConfigError e = loadError(copy.dir());
    EXPECT_EQ(e.file, copy.file("noise.yaml")) << k.fault;
    EXPECT_EQ(e.key, k.key) << k.fault << ": " << e.what();
    EXPECT_TRUE(contains(e.reason, k.reason_part)) << e.what();
  }
}

TEST(ConfigLoader, ValidationMustAcceptSaturatedCommands) {
  ConfigCopy copy;
  copy.replace("failsafe.yaml", "surface_max_deg: 25.0", "surface_max_deg: 20.0");
  const ConfigError e = loadError(copy.dir());
  EXPECT_EQ(e.file, copy.file("failsafe.yaml"));
  EXPECT_EQ(e.key, "validation.surface_max_deg");
  EXPECT_TRUE(contains(e.reason, "at least controller.yaml surface_limit_deg (25)")) << e.what();
}
