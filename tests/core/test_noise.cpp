// Sensors: clean measurement and the noise injector (delay, switch-on, bias, sigma, seed).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "fcs/core/sensors.hpp"

namespace fcs {
namespace {

constexpr double kTs = 0.005;

// A clean sample whose every channel is distinct and changes with k.
SensorSample cleanSample(std::int64_t k) {
  SensorSample s;
  s.step = k;
  s.t_s = static_cast<double>(k) * kTs;
  for (int i = 0; i < ch::kCount; ++i) s.y[i] = 0.01 * (i + 1) + 1e-3 * static_cast<double>(k) * (i + 1);
  s.thrust_N = 40.0 + static_cast<double>(k);
  return s;
}

NoiseConfig quietConfig() {
  NoiseConfig c;
  c.switch_on_s = 1e9;  // never
  return c;
}

TEST(NoiseInjector, DelaysEveryChannelByOneSample) {
  // GIVEN the default one-sample delay and no noise yet
  NoiseInjector inj(quietConfig());
  for (std::int64_t k = 0; k < 50; ++k) {
    // WHEN the clean sample k goes in
    const SensorSample out = inj.step(cleanSample(k));
    // THEN the clean sample k-1 comes out (k = 0: clean 0) with its time, delivered in step k
    // (the step its consumers compute it in: step_order.hpp)
    const SensorSample expected = cleanSample(k == 0 ? 0 : k - 1);
    EXPECT_EQ(out.y, expected.y) << "k = " << k;
    EXPECT_EQ(out.step, k);
    EXPECT_EQ(out.t_s, expected.t_s);
    EXPECT_EQ(out.thrust_N, expected.thrust_N);
  }
}

TEST(NoiseInjector, LongerDelayAndZeroDelay) {
  // GIVEN delays of 3 and 0 samples THEN the output at k is clean max(k - delay, 0)
  for (const int delay : {0, 3}) {
    NoiseConfig c = quietConfig();
    c.delay_samples = delay;
    NoiseInjector inj(c);
    for (std::int64_t k = 0; k < 20; ++k)
      EXPECT_EQ(inj.step(cleanSample(k)).y, cleanSample(std::max<std::int64_t>(k - delay, 0)).y)
          << "delay " << delay << ", k = " << k;
  }
  NoiseConfig bad = quietConfig();
  bad.delay_samples = NoiseInjector::kMaxDelay + 1;
  EXPECT_THROW(NoiseInjector{bad}, std::invalid_argument);
  bad.delay_samples = -1;
  EXPECT_THROW(NoiseInjector{bad}, std::invalid_argument);
}

TEST(NoiseInjector, NoNoiseBeforeSwitchOnThenNoiseOnConfiguredChannels) {
  // GIVEN noise switching on just before 1 s
  NoiseConfig c;
  c.switch_on_s = 0.9975;  // between samples 199 (0.995 s) and 200 (1.0 s)
  NoiseInjector inj(c);
  int noisy_samples = 0;
  for (std::int64_t k = 0; k < 400; ++k) {
    const SensorSample clean = cleanSample(k);
    const SensorSample out = inj.step(clean);
    const SensorSample delayed = cleanSample(k == 0 ? 0 : k - 1);
    // THEN a sample delivered before 1 s is exactly the delayed clean one
    if (clean.t_s < c.switch_on_s - 1e-12) {
      EXPECT_EQ(out.y, delayed.y) << "k = " << k;
    } else {
      // and from 1 s on, alpha beta p q r are corrupted while the noise-free channels are untouched
      for (int i = 0; i < 5; ++i) EXPECT_NE(out.y[i], delayed.y[i]) << "k = " << k << ", channel " << i;
      for (int i = 5; i < ch::kCount; ++i) EXPECT_EQ(out.y[i], delayed.y[i]) << "k = " << k << ", channel " << i;
      EXPECT_EQ(out.thrust_N, delayed.thrust_N);
      ++noisy_samples;
    }
  }
  EXPECT_EQ(noisy_samples, 200);
}

TEST(NoiseInjector, NoiseHasConfiguredBiasAndSigmaPerChannel) {
  // GIVEN noise on from the start, with the spec's bias and sigma, and different values per channel
  NoiseConfig c;
  c.switch_on_s = 0.0;
  c.seed = 12345;
  c.sigma[ch::kV] = 0.5;   // one extra noisy channel with its own sigma and bias
  c.bias[ch::kV] = -0.3;
  c.bias[ch::kH] = 2.0;    // a bias without noise
  NoiseInjector inj(c);
  const int N = 40000;
  SensorVector sum = SensorVector::Zero(), sum_sq = SensorVector::Zero();
  SensorVector max_dev = SensorVector::Zero();
  for (std::int64_t k = 0; k < N; ++k) {
    const SensorSample out = inj.step(cleanSample(k));
    const SensorVector e = out.y - cleanSample(k == 0 ? 0 : k - 1).y;
    sum += e;
    sum_sq += e.cwiseAbs2();
    max_dev = max_dev.cwiseMax((e - c.bias).cwiseAbs());
  }
  // THEN the per-channel sample mean is the bias (within 4 standard errors sigma / sqrt(N)) and the
  // sample std is sigma (within 4 standard errors ~ sigma / sqrt(2 N))
  for (int i = 0; i < ch::kCount; ++i) {
    const double mean = sum[i] / N;
    const double sd = std::sqrt(std::max(0.0, sum_sq[i] / N - mean * mean));
    const double sigma = c.sigma[i];
    if (sigma > 0.0) {
      EXPECT_NEAR(mean, c.bias[i], 4.0 * sigma / std::sqrt(N)) << "channel " << i;
      EXPECT_NEAR(sd, sigma, 4.0 * sigma / std::sqrt(2.0 * N)) << "channel " << i;
    } else {
      // noise-free channels get exactly their (here zero or constant) bias
      EXPECT_NEAR(max_dev[i], 0.0, 1e-12) << "channel " << i;
    }
  }
}

std::vector<SensorVector> noisyRun(std::uint64_t seed) {
  NoiseConfig c;
  c.switch_on_s = 0.0;
  c.seed = seed;
  NoiseInjector inj(c);
  std::vector<SensorVector> out;
  for (std::int64_t k = 0; k < 100; ++k) out.push_back(inj.step(cleanSample(k)).y);
  return out;
}

TEST(NoiseInjector, SameSeedGivesIdenticalOutputDifferentSeedDiffers) {
  // GIVEN two injectors with seed 7 and one with seed 8
  const auto a = noisyRun(7), b = noisyRun(7), d = noisyRun(8);
  int differing = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    // THEN the same seed reproduces every value bit for bit
    EXPECT_EQ(a[k], b[k]) << "k = " << k;
    for (int i = 0; i < 5; ++i) differing += a[k][i] != d[k][i];
  }
  // and another seed changes every noisy value
  EXPECT_EQ(differing, 500);
}

TEST(NoiseInjector, SequenceDoesNotDependOnSwitchOnTime) {
  // GIVEN the same seed, noise on from 0 s in one run and from 0.2475 s in the other
  // THEN after switch-on both deliver the same noise (one deviate per channel per sample either way)
  NoiseConfig early, late;
  early.switch_on_s = 0.0;
  late.switch_on_s = 0.2475;
  NoiseInjector a(early), b(late);
  for (std::int64_t k = 0; k < 100; ++k) {
    const SensorSample ya = a.step(cleanSample(k)), yb = b.step(cleanSample(k));
    if (cleanSample(k).t_s >= 0.2475) {
      EXPECT_EQ(ya.y, yb.y) << "k = " << k;
    }
  }
}

TEST(Sensors, MeasureCleanReadsTheTruth) {
  // GIVEN a plant truth WHEN measured cleanly THEN each channel is the matching true quantity
  PlantTruth t;
  t.step = 42;
  t.t_s = 0.21;
  t.x << 1, 2, -150, 21, 0.5, 1.5, 0.1, 0.05, 1.2, 0.3, -0.2, 0.1;
  t.servo_rad = Vec3(0.01, -0.02, 0.03);
  t.surface_rad = t.servo_rad + Vec3::Constant(deg2rad(0.3));
  t.V_mps = 21.06;
  t.alpha_rad = 0.071;
  t.beta_rad = 0.024;
  t.thrust_N = 33.0;
  const SensorSample s = measureClean(t);
  EXPECT_EQ(s.step, 42);
  EXPECT_EQ(s.t_s, 0.21);
  EXPECT_EQ(s.y[ch::kAlpha], 0.071);
  EXPECT_EQ(s.y[ch::kBeta], 0.024);
  EXPECT_EQ(s.y[ch::kP], 0.3);
  EXPECT_EQ(s.y[ch::kQ], -0.2);
  EXPECT_EQ(s.y[ch::kR], 0.1);
  EXPECT_EQ(s.euler(), Vec3(0.1, 0.05, 1.2));
  EXPECT_EQ(s.V(), 21.06);
  EXPECT_EQ(s.y[ch::kH], 150.0);
  EXPECT_EQ(s.servo(), t.servo_rad);  // the position sensor does not see the bias
  EXPECT_EQ(s.thrust_N, 33.0);
}

}  // namespace
}  // namespace fcs
