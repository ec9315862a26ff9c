// Model uncertainty: the plant's coefficients scaled by (1 + F) for F = +/-0.3
// while EKF and controller keep the nominal model (spec: "Uncertainty").
#include <gtest/gtest.h>

#include <cmath>

#include "harness.hpp"

namespace fcs::test {
namespace {

struct UncertaintyCase {
  double F;
  ControllerFeed feed;
};

class UncertainPlant : public ::testing::TestWithParam<UncertaintyCase> {};

TEST_P(UncertainPlant, StaysStableAndTracksThroughThePaperScenario) {
  // GIVEN the paper scenario on a plant with uniformly scaled coefficients
  ClosedLoopConfig c = paperConfig(GetParam().feed);
  c.plant.scale = AeroScale::uniform(GetParam().F);
  ClosedLoopHarness h(c);
  // WHEN it flies all 60 s
  h.runToEnd();
  const RunMetrics m = h.metrics();
  // THEN nothing diverges: finite, surfaces within limits, attitude errors bounded
  EXPECT_TRUE(m.finite);
  EXPECT_LE(m.max_abs_surface_rad, deg2rad(25.0) + 1e-12);
  double worst_phi = 0.0, worst_beta = 0.0;
  for (const ClosedLoopSample& s : h.samples()) {
    worst_phi = std::max(worst_phi, std::abs(s.truth.x[rb::kPhi] - s.control.y_c[att::kPhi]));
    worst_beta = std::max(worst_beta, std::abs(s.truth.beta_rad));
  }
  // Stability bounds (not tracking targets): no excursion a divergent loop would reach.
  EXPECT_LT(rad2deg(worst_phi), 15.0);
  EXPECT_LT(rad2deg(worst_beta), 10.0);
  // Tracking quality where the EKF is in the loop.
  if (GetParam().feed == ControllerFeed::kEkf) {
    EXPECT_LE(rad2deg(m.tracking_post[att::kPhi].rms), 1.0);
    EXPECT_LE(rad2deg(m.tracking_post[att::kBeta].rms), 1.0);
  }
}

INSTANTIATE_TEST_SUITE_P(PlusMinusThirtyPercent, UncertainPlant,
                         ::testing::Values(UncertaintyCase{+0.3, ControllerFeed::kEkf},
                                           UncertaintyCase{-0.3, ControllerFeed::kEkf},
                                           UncertaintyCase{0.0, ControllerFeed::kEkf},
                                           UncertaintyCase{+0.3, ControllerFeed::kRaw},
                                           UncertaintyCase{-0.3, ControllerFeed::kRaw}),
                         [](const auto& param_info) {
                           std::string name = param_info.param.F > 0 ? "Plus30" : (param_info.param.F < 0 ? "Minus30" : "Nominal");
                           return name + (param_info.param.feed == ControllerFeed::kEkf ? "EkfIn" : "EkfOut");
                         });

}  // namespace
}  // namespace fcs::test
