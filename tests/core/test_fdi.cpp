// ChannelFdi (fdi.hpp) on synthetic innovations: each test isolates the channel
// it is for, names it, and the channel returns after recover_s of consistency;
// white unit innovations and a noise-free reading that holds still isolate nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fcs/core/fdi.hpp"
#include "fcs/core/random.hpp"

namespace fcs {
namespace {

constexpr double kTs = 0.005;
const Vec5 kSigma = (Vec5() << 0.035, 0.035, 0.087, 0.087, 0.087).finished();

/// Steps the FDI with white unit innovations and a noisy reading, `change` altering channel `c`
/// (z, reading) at sample k; returns the first sample channel c was isolated at (-1: never).
template <class Change>
int run(ChannelFdi& fdi, Rng& rng, int samples, int c, Change change, int* other_isolations = nullptr) {
  int first = -1;
  for (int k = 0; k < samples; ++k) {
    Vec5 z, reading, x_hat = Vec5::Zero();
    for (int i = 0; i < 5; ++i) {
      z[i] = rng.normal();
      reading[i] = kSigma[i] * rng.normal();
    }
    change(k, z[c], reading[c], x_hat[c]);
    const FdiOutput& o = fdi.step(z, x_hat, reading);
    if (first < 0 && (o.isolated >> c & 1u)) first = k;
    if (other_isolations) *other_isolations += __builtin_popcount(o.newly_isolated & ~(1u << c));
  }
  return first;
}

TEST(ChannelFdi, WhiteUnitInnovationsIsolateNothingOverAnHour) {
  ChannelFdi fdi(FdiConfig{}, kTs, kSigma);
  Rng rng(7);
  run(fdi, rng, 720000, 0, [](int, double&, double&, double&) {});
  EXPECT_EQ(fdi.output().isolations, 0u);
  for (const Vec3& p : fdi.output().peak_ratio) EXPECT_LT(p.maxCoeff(), 0.8);  // the default thresholds' margin on white noise
}

TEST(ChannelFdi, ABiasStepIsIsolatedByTheCusumAndReturnsWhenItEnds) {
  FdiConfig cfg;
  ChannelFdi fdi(cfg, kTs, kSigma);
  Rng rng(1);
  int others = 0;
  // GIVEN innovations of alpha shifted by one sigma over samples [1000, 2000)
  const int first = run(fdi, rng, 1000 + 1000 + 2000, 0, [](int k, double& z, double&, double&) {
    if (k >= 1000 && k < 2000) z += 1.0;
  }, &others);
  // THEN alpha is isolated by the CUSUM within ~h / (1 - k) samples (2x for the noise), named, and back before the end
  ASSERT_GE(first, 1000);
  EXPECT_LT(first - 1000, 2.0 * cfg.cusum_threshold / (1.0 - cfg.cusum_slack));
  EXPECT_EQ(fdi.output().isolations, 1u);
  EXPECT_EQ(fdi.output().isolated, 0u);  // recovered: 2000 samples (10 s) of consistency after the step ended
  EXPECT_EQ(others, 0);
}

TEST(ChannelFdi, AnIsolatedChannelReturnsOnlyAfterRecoverSOfConsistency) {
  FdiConfig cfg;
  cfg.recover_s = 1.0;
  ChannelFdi fdi(cfg, kTs, kSigma);
  Rng rng(2);
  run(fdi, rng, 400, 3, [](int, double& z, double&, double&) { z += 3.0; });
  ASSERT_TRUE(fdi.output().isolated & (1u << 3));
  EXPECT_EQ(fdi.output().cause[3], FdiTest::kCusum);
  // WHEN the innovations are consistent again: the CUSUM (clamped at h) falls to half of it in h / 2k samples,
  // the chi^2 mean (~9) below half its threshold in chi2_window_s ln(9 / 1.5); then recover_s must pass
  int back = -1;
  for (int k = 0; k < 2000 && back < 0; ++k) {
    Vec5 z = Vec5::Zero(), reading;
    for (int i = 0; i < 5; ++i) reading[i] = kSigma[i] * rng.normal();
    if (!(fdi.step(z, Vec5::Zero(), reading).isolated & (1u << 3))) back = k;
  }
  ASSERT_GT(back, 0);
  EXPECT_GE(back * kTs, cfg.recover_s - 1e-9);
  const double decay_s = std::max(cfg.cusum_threshold / (2 * cfg.cusum_slack) * kTs,
                                  cfg.chi2_window_s * std::log(9.0 / (cfg.recover_fraction * cfg.chi2_threshold)));
  EXPECT_LE(back * kTs, cfg.recover_s + decay_s + 0.05);
}

TEST(ChannelFdi, MoreNoiseIsIsolatedByTheChiSquareTest) {
  ChannelFdi fdi(FdiConfig{}, kTs, kSigma);
  Rng rng(3);
  const int first = run(fdi, rng, 2000, 1, [](int k, double& z, double&, double&) {
    if (k >= 500) z *= 2.5;
  });
  ASSERT_GE(first, 500);
  EXPECT_EQ(fdi.output().cause[1], FdiTest::kChi2);
  EXPECT_LT((first - 500) * kTs, 1.0);
}

TEST(ChannelFdi, ANoisyReadingThatRepeatsIsStuckWithinStuckSamples) {
  FdiConfig cfg;
  ChannelFdi fdi(cfg, kTs, kSigma);
  Rng rng(4);
  double held = 0.0;
  const int first = run(fdi, rng, 1000, 3, [&](int k, double&, double& y, double&) {
    if (k == 600) held = y;
    if (k >= 600) y = held;
  });
  EXPECT_EQ(first, 600 + cfg.stuck_samples);
  EXPECT_EQ(fdi.output().cause[3], FdiTest::kStuck);
}

TEST(ChannelFdi, ANoiseFreeReadingThatHoldsStillIsNoStuckSensor) {
  ChannelFdi fdi(FdiConfig{}, kTs, kSigma);
  Rng rng(5);
  // GIVEN r reading exactly 0 (wings level, no noise yet) with consistent innovations
  run(fdi, rng, 2000, 4, [](int, double&, double& y, double&) { y = 0.0; });
  EXPECT_EQ(fdi.output().isolations, 0u);
}

TEST(ChannelFdi, InnovationsLaggingTheEstimatesRateAreADelay) {
  ChannelFdi fdi(FdiConfig{}, kTs, kSigma);
  Rng rng(6);
  // GIVEN q oscillating at 1 Hz, amplitude 8 sigma, read 40 ms late: z ~ -tau qdot / sigma (GLR ~ 2 per sample)
  const double tau = 0.04, w = 2.0 * kPi, a = 8.0 * kSigma[3];
  const int first = run(fdi, rng, 4000, 3, [&](int k, double& z, double&, double& x) {
    const double t = k * kTs;
    x = a * std::sin(w * t);
    if (k >= 1000) z += -tau * a * w * std::cos(w * t) / kSigma[3];
  });
  ASSERT_GE(first, 1000);
  EXPECT_EQ(fdi.output().cause[3], FdiTest::kDelay);
  EXPECT_LT((first - 1000) * kTs, 1.0);
}

TEST(ChannelFdi, DisabledIsolatesNothing) {
  FdiConfig cfg;
  cfg.enabled = false;
  ChannelFdi fdi(cfg, kTs, kSigma);
  Rng rng(8);
  run(fdi, rng, 500, 0, [](int, double& z, double&, double&) { z += 5.0; });
  EXPECT_EQ(fdi.output().isolations, 0u);
}

}  // namespace
}  // namespace fcs
