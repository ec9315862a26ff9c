// fcs::config presets (fcs/config/preset.hpp): a preset file is a list of --param
// overrides, checked through the loader's override path, its faults named by
// preset file and entry.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config_copy.hpp"
#include "fcs/config/load.hpp"
#include "fcs/config/preset.hpp"

namespace {

using fcs::config::ConfigError;
using fcs::config::loadPreset;

/// The ConfigError of loading the preset `text` (written into a copy of config/presets/).
ConfigError presetError(const std::string& text) {
  ConfigCopy copy;
  fs::create_directories(copy.dir() / "presets");
  copy.write("presets/bad.yaml", text);
  try {
    loadPreset(copy.dir() / "presets" / "bad.yaml", copy.dir());
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file, copy.file("presets/bad.yaml"));
    return e;
  }
  ADD_FAILURE() << "the preset loaded:\n" << text;
  return ConfigError("", "", "");
}

TEST(Preset, ABareNameIsAShippedPresetAndAPathIsTakenAsIs) {
  EXPECT_EQ(fcs::config::presetPath("fast_roll", kShipped), kShipped / "presets" / "fast_roll.yaml");
  EXPECT_EQ(fcs::config::presetPath("my/fast.yaml", kShipped), fs::path("my/fast.yaml"));
  EXPECT_EQ(fcs::config::presetPath("fast.yaml", kShipped), fs::path("fast.yaml"));
}

TEST(Preset, TheShippedFastRollPresetChangesTheControllerAndNothingElse) {
  // GIVEN the shipped fast_roll preset
  const fcs::config::Preset p = loadPreset(fcs::config::presetPath("fast_roll", kShipped), kShipped);
  ASSERT_FALSE(p.params.empty());
  EXPECT_FALSE(p.description.empty());
  // WHEN it is applied to the shipped config
  const fcs::ClosedLoopConfig base = fcs::config::loadConfig(kShipped);
  const fcs::ClosedLoopConfig fast =
      fcs::config::loadFiles(kShipped, "paper", fcs::config::configFiles(), p.params);
  // THEN only controller.yaml keys are among its entries, and the controller differs
  for (const std::string& entry : p.params) EXPECT_EQ(entry.rfind("controller.", 0), 0u) << entry;
  EXPECT_TRUE(fast.controller.filter1.wn_radps != base.controller.filter1.wn_radps ||
              fast.controller.c1 != base.controller.c1 || fast.controller.c2 != base.controller.c2);
  EXPECT_EQ(fast.ekf.sigma_meas, base.ekf.sigma_meas);
  EXPECT_EQ(fast.plant.Ts_s, base.plant.Ts_s);
}

TEST(Preset, ANodeTakesTheEntriesForItsOwnFiles) {
  fcs::config::Preset p;
  p.params = {"controller.c1=0.97", "ekf.sigma_alpha_deg=0.5", "controller.c2=0.97"};
  EXPECT_EQ(fcs::config::presetParamsFor(p, fcs::config::nodeFiles("fcs_controller_node")),
            (std::vector<std::string>{"controller.c1=0.97", "controller.c2=0.97"}));
  EXPECT_EQ(fcs::config::presetParamsFor(p, fcs::config::nodeFiles("fcs_ekf_node")),
            (std::vector<std::string>{"ekf.sigma_alpha_deg=0.5"}));
  EXPECT_TRUE(fcs::config::presetParamsFor(p, fcs::config::nodeFiles("fcs_record")).empty());
}

TEST(Preset, AnEntryWithABadValueIsNamedByPresetFileAndIndex) {
  const ConfigError e = presetError("description: x\nparams:\n  - controller.c2=0.97\n  - controller.c1=2\n");
  EXPECT_EQ(e.key, "params[1]");
  EXPECT_NE(e.reason.find("'controller.c1=2'"), std::string::npos) << e.what();
  EXPECT_NE(e.reason.find("c1: must be in (0, 1), got 2"), std::string::npos) << e.what();
}

TEST(Preset, AnEntryNamingAnUnknownKeyOrFileIsRefused) {
  EXPECT_NE(presetError("description: x\nparams: [controller.filter1.wn=6]\n").reason.find("unknown key"),
            std::string::npos);
  EXPECT_NE(presetError("description: x\nparams: [contoller.c1=0.9]\n").reason.find("unknown config file"),
            std::string::npos);
  EXPECT_NE(presetError("description: x\nparams: [c1]\n").reason.find("expected FILE.KEY=VALUE"), std::string::npos);
}

TEST(Preset, TheFileMustHoldADescriptionAndANonEmptyListOfTexts) {
  EXPECT_EQ(presetError("params: [controller.c1=0.97]\n").key, "description");
  EXPECT_EQ(presetError("description: x\n").key, "params");
  EXPECT_EQ(presetError("description: x\nparams: []\n").key, "params");
  EXPECT_EQ(presetError("description: x\nparams: [[1, 2]]\n").key, "params[0]");
  EXPECT_EQ(presetError("description: x\nparams: [controller.c1=0.97]\nparam: 1\n").key, "param");
  EXPECT_EQ(presetError("- controller.c1=0.97\n").key, "");
}

TEST(Preset, AMissingPresetFileSaysWhereShippedOnesLive) {
  try {
    loadPreset(kShipped / "presets" / "no_such.yaml", kShipped);
    FAIL() << "a missing preset loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(e.reason.find("cannot open preset file"), std::string::npos) << e.what();
    EXPECT_NE(e.reason.find("presets/NAME.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
