// fcs::config: a node loads only its own files (nodeFiles, loadFiles), and --param
// overrides are applied before the checks, so they are checked as the files are.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config_copy.hpp"
#include "fcs/config/load.hpp"

namespace {

using fcs::config::ConfigError;
using fcs::config::loadFiles;
using fcs::config::nodeFiles;

/// The ConfigError of loading the files of `node` from `dir` with `params`.
ConfigError nodeError(const fs::path& dir, const std::string& node, const std::vector<std::string>& params = {}) {
  try {
    fcs::config::checkOverrides(dir, node, params);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << node << " would start";
  return ConfigError("", "", "");
}

fcs::ClosedLoopConfig controllerConfig(const std::vector<std::string>& params) {
  return loadFiles(kShipped, "paper", nodeFiles("fcs_controller_node"), params);
}

TEST(NodeFiles, EveryNodeLoadsTheSharedFilesAndItsOwn) {
  EXPECT_EQ(nodeFiles("fcs_controller_node"),
            (std::vector<std::string>{"airframe", "plant", "controller", "failsafe", "scenario"}));
  EXPECT_EQ(nodeFiles("fcs_plant_node"),
            (std::vector<std::string>{"airframe", "actuators", "plant", "failsafe", "scenario"}));
  EXPECT_EQ(nodeFiles("fcs_record"), (std::vector<std::string>{"airframe", "plant"}));
  // A node of one's own, in no table: the shared files and those of every topic reader.
  EXPECT_EQ(nodeFiles("fcs_my_imu_driver"), (std::vector<std::string>{"airframe", "plant", "failsafe", "scenario"}));
}

TEST(NodeFiles, ABrokenControllerFileStopsTheControllerAlone) {
  ConfigCopy copy;
  copy.replace("controller.yaml", "c1: 0.98", "c1: 1.5");
  const ConfigError e = nodeError(copy.dir(), "fcs_controller_node");
  EXPECT_EQ(std::string(e.what()),
            "config error: " + copy.file("controller.yaml") + ": c1: must be in (0, 1), got 1.5");
  for (const char* node : {"fcs_plant_node", "fcs_noise_node", "fcs_ekf_node", "fcs_reference_node",
                           "fcs_monitor_node", "fcs_record"})
    EXPECT_NO_THROW(fcs::config::checkOverrides(copy.dir(), node, {})) << node;
}

TEST(NodeFiles, FilesANodeDoesNotLoadAreNotOpened) {
  ConfigCopy copy;
  for (const char* f : {"actuators.yaml", "noise.yaml", "controller.yaml"}) fs::remove(copy.dir() / f);
  EXPECT_NO_THROW(fcs::config::checkOverrides(copy.dir(), "fcs_ekf_node", {}));
  EXPECT_EQ(nodeError(copy.dir(), "fcs_controller_node").file, copy.file("controller.yaml"));
  fs::remove(copy.dir() / "ekf.yaml");
  fs::remove(copy.dir() / "failsafe.yaml");
  fs::remove_all(copy.dir() / "scenarios");
  EXPECT_NO_THROW(fcs::config::checkOverrides(copy.dir(), "fcs_record", {}));
}

TEST(NodeFiles, TheFilesLoadedEqualTheWholeLoad) {
  const fcs::ClosedLoopConfig all = fcs::config::loadConfig(kShipped);
  const fcs::ClosedLoopConfig c = controllerConfig({});
  EXPECT_EQ(c.controller.c1, all.controller.c1);
  EXPECT_EQ(c.controller.Ts_s, all.controller.Ts_s);
  EXPECT_EQ(c.validation.max_age_s, all.validation.max_age_s);
  EXPECT_EQ(c.scenario.duration_s, all.scenario.duration_s);
  EXPECT_EQ(c.plant.airframe.mass_kg, all.plant.airframe.mass_kg);
}

TEST(NodeFiles, TheCrossFileCheckRunsWhenBothFilesAreLoaded) {
  ConfigCopy copy;
  copy.replace("controller.yaml", "surface_limit_deg: 25.0", "surface_limit_deg: 30.0");
  EXPECT_EQ(nodeError(copy.dir(), "fcs_controller_node").key, "validation.surface_max_deg");
  EXPECT_NO_THROW(fcs::config::checkOverrides(copy.dir(), "fcs_plant_node", {}));  // loads no controller.yaml
}

TEST(Overrides, AGoodValueIsApplied) {
  const fcs::ClosedLoopConfig c = controllerConfig(
      {"controller.c1=0.97", "controller.filter1.wn_radps=6", "controller.g2bar_radps2_per_rad=[1, 2, 3]",
       "controller.feed=raw", "plant.sample_period_s=0.01", "controller.c1=0.96"});
  EXPECT_EQ(c.controller.c1, 0.96);  // the last one wins
  EXPECT_EQ(c.controller.filter1.wn_radps, 6.0);
  EXPECT_EQ(c.controller.g2bar, fcs::Vec3(1, 2, 3));
  EXPECT_EQ(c.feed, fcs::ControllerFeed::kRaw);
  EXPECT_EQ(c.controller.Ts_s, 0.01);
  EXPECT_EQ(loadFiles(kShipped, "paper", nodeFiles("fcs_ekf_node"), {"ekf.sigma_alpha_deg=0.5"}).ekf.sigma_meas[0],
            fcs::deg2rad(0.5));
}

TEST(Overrides, ABadValueIsRefusedAsInTheFile) {
  ConfigError e = nodeError(kShipped, "fcs_controller_node", {"controller.c1=2"});
  EXPECT_EQ(e.param, "controller.c1=2");
  EXPECT_EQ(std::string(e.what()), "--param controller.c1=2: config error: " + (kShipped / "controller.yaml").string() +
                                       ": c1: must be in (0, 1), got 2");
  e = nodeError(kShipped, "fcs_controller_node", {"controller.filter1.magnitude_limit_deg=[1, 2, x]"});
  EXPECT_EQ(e.key, "filter1.magnitude_limit_deg[2]");
  EXPECT_EQ(e.reason, "expected a number, got 'x'");
  EXPECT_EQ(e.param, "controller.filter1.magnitude_limit_deg=[1, 2, x]");
  e = nodeError(kShipped, "fcs_controller_node", {"controller.c1=[1, 2"});
  EXPECT_EQ(e.key, "c1");
  EXPECT_EQ(e.reason.rfind("YAML syntax error in the value at line 1", 0), 0u) << e.reason;
  e = nodeError(kShipped, "fcs_controller_node", {"controller.feed=both"});
  EXPECT_EQ(e.reason, "must be one of ekf, raw, got 'both'");
  e = nodeError(kShipped, "fcs_controller_node", {"controller.c1='0.5'"});  // quoted: a string, as in the file
  EXPECT_EQ(e.reason, "expected a number, got '0.5'");
}

TEST(Overrides, AValueMadeBadByTheFileIsTheFilesError) {
  ConfigCopy copy;
  copy.replace("controller.yaml", "c2: 0.98", "c2: 3");
  const ConfigError e = nodeError(copy.dir(), "fcs_controller_node", {"controller.c1=0.5"});
  EXPECT_EQ(e.key, "c2");
  EXPECT_EQ(e.param, "");
}

TEST(Overrides, AnUnknownKeyListsTheAllowedKeys) {
  ConfigError e = nodeError(kShipped, "fcs_controller_node", {"controller.filter1.wn=6"});
  EXPECT_EQ(std::string(e.what()),
            "--param controller.filter1.wn=6: config error: " + (kShipped / "controller.yaml").string() +
                ": filter1.wn: unknown key; allowed keys: wn_radps, zeta, magnitude_limit_deg, rate_limit_degps, "
                "accel_limit_degps2");
  e = nodeError(kShipped, "fcs_controller_node", {"controller.c1.x=1"});
  EXPECT_EQ(e.key, "c1");
  EXPECT_EQ(e.reason, "not a map, has no key 'x'");
}

TEST(Overrides, AnUnknownFileOrOneTheNodeDoesNotLoadIsAnError) {
  ConfigError e = nodeError(kShipped, "fcs_controller_node", {"contoller.c1=0.9"});
  EXPECT_EQ(std::string(e.what()), "--param contoller.c1=0.9: config error: unknown config file 'contoller'; "
                                   "allowed: airframe, plant, controller, failsafe, scenario");
  e = nodeError(kShipped, "fcs_controller_node", {"ekf.sigma_alpha_deg=0.5"});
  EXPECT_EQ(e.reason, "a file this node does not load: ekf; allowed: airframe, plant, controller, failsafe, scenario");
  for (const char* bad : {"controller.c1", "c1=0.9", ".c1=0.9", "controller.=0.9"}) {
    e = nodeError(kShipped, "fcs_controller_node", {bad});
    EXPECT_EQ(e.param, bad);
    EXPECT_EQ(e.reason, "expected FILE.KEY=VALUE (e.g. controller.c1=0.97, controller.filter1.wn_radps=6)") << bad;
  }
}

TEST(Overrides, TheScenarioFileIsNamedScenario) {
  const fcs::ClosedLoopConfig c = controllerConfig({"scenario.duration_s=100"});
  EXPECT_EQ(c.scenario.duration_s, 100.0);
  EXPECT_EQ(nodeError(kShipped, "fcs_controller_node", {"scenario.duration_s=0"}).param, "scenario.duration_s=0");
}

}  // namespace
