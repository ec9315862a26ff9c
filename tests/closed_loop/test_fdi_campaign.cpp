// The FDI over a reduced fault-free Monte Carlo campaign (config/montecarlo.yaml's
// ranges, the campaign's first 50 runs): no channel is ever isolated, and no
// test's statistic comes near its threshold. The full 1000-run figure and the
// isolation campaign per fault kind: fcs_fdi_bench (docs/fault-tolerance.md).
#include <gtest/gtest.h>

#include <cstdio>

#include "fcs/config/load.hpp"
#include "fdi_campaign.hpp"

namespace fcs::sim {
namespace {

TEST(FdiCampaign, FiftyFaultFreeRunsOverTheCampaignRangesRaiseNoAlarm) {
  // GIVEN the shipped configuration and campaign ranges
  const ClosedLoopConfig base = config::loadConfig(FCS_CONFIG_DIR);
  const CampaignConfig ranges = loadCampaign(std::string(FCS_CONFIG_DIR) + "/montecarlo.yaml");
  Vec3 peak = Vec3::Zero();
  for (std::uint64_t i = 0; i < 50; ++i) {
    // WHEN run i of campaign seed 1 is flown with the FDI on
    const FdiFreeRun r = flyFaultFree(base, ranges, 1, i);
    // THEN nothing is isolated
    EXPECT_EQ(r.isolations, 0u) << "run " << i << ": " << fdiChannelName(r.first_channel) << " "
                                << fdiTestName(r.first_cause) << " at " << r.first_t_s << " s";
    peak = peak.cwiseMax(r.peak_ratio);
  }
  std::printf("peak statistic / threshold over 50 runs: cusum %.3f, chi2 %.3f, delay %.3f\n", peak[0], peak[1],
              peak[2]);
  EXPECT_LT(peak.maxCoeff(), 1.0);
}

}  // namespace
}  // namespace fcs::sim
