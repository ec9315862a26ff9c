// The fast roll preset (config/presets/fast_roll.yaml, docs/presets.md) against the
// paper's roll claim on the +20 deg step of the paper scenario: 2 % settling within
// 0.6 s, overshoot within 2 %, no servo at its rate limit for more than 50 ms.
#include <gtest/gtest.h>

#include "fcs/config/load.hpp"
#include "fcs/config/preset.hpp"
#include "harness.hpp"

namespace fcs::test {
namespace {

TEST(FastRollPreset, RollStepSettlesWithinSixTenthsWithLittleOvershootAndNoLongRateLimit) {
  // GIVEN the shipped config with the fast_roll preset, EKF in the loop, the paper scenario up to
  // the end of the roll step's window (8 s: 3 s after the step, before the noise)
  const std::filesystem::path dir = FCS_CONFIG_DIR;
  const config::Preset preset = config::loadPreset(config::presetPath("fast_roll", dir), dir);
  ClosedLoopConfig c = config::loadFiles(dir, "paper", config::configFiles(), preset.params);
  c.feed = ControllerFeed::kEkf;
  c.scenario.duration_s = 8.0;
  // WHEN it flies
  ClosedLoopHarness h(c);
  h.runToEnd();
  const RunMetrics m = h.metrics();
  // THEN the +20 deg roll step at 5 s meets the three targets
  ASSERT_FALSE(m.steps.empty());
  const StepMetrics& roll = m.steps.front();
  ASSERT_EQ(roll.channel, att::kPhi);
  ASSERT_DOUBLE_EQ(roll.t_s, 5.0);
  ASSERT_DOUBLE_EQ(roll.window_s, 3.0);
  ASSERT_TRUE(roll.settle2_s.has_value()) << "the roll step never settled";
  EXPECT_LE(*roll.settle2_s, 0.6);
  EXPECT_LE(roll.overshoot_pct, 2.0);
  EXPECT_LE(roll.rate_limited_s, 0.050 + 1e-9);
  EXPECT_TRUE(m.finite);
}

}  // namespace
}  // namespace fcs::test
