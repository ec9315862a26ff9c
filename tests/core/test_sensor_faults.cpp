// Fault modes of the noise injector (sensor_faults.hpp), and the EKF's answers
// to them: predict-only through gaps, NIS gating of spikes (ekf.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fcs/core/closed_loop.hpp"
#include "fcs/core/sensors.hpp"

namespace fcs {
namespace {

constexpr double kTs = 0.005;

SensorSample rampSample(std::int64_t k) {
  SensorSample s;
  s.step = k;
  s.t_s = static_cast<double>(k) * kTs;
  for (int i = 0; i < ch::kCount; ++i) s.y[i] = 0.01 * (i + 1) + 1e-3 * static_cast<double>(k);
  return s;
}

NoiseConfig quiet() {
  NoiseConfig c;
  c.switch_on_s = 1e9;
  c.delay_samples = 0;
  return c;
}

SensorFault fault(FaultKind kind, std::uint32_t channels, double start_s, double end_s) {
  SensorFault f;
  f.kind = kind;
  f.channels = channels;
  f.start_s = start_s;
  f.end_s = end_s;
  return f;
}

TEST(SensorFaults, DropoutBurstsReadNaNOnTheirChannelsOnly) {
  NoiseConfig c = quiet();
  SensorFault f = fault(FaultKind::kDropout, 1u << ch::kQ, 0.1, 0.2);
  f.probability = 1.0;
  f.burst_samples = 3;
  c.faults.fault[0] = f;
  c.faults.used[0] = true;
  NoiseInjector n(c);
  int nan_q = 0;
  for (int k = 0; k < 100; ++k) {
    const SensorSample out = n.step(rampSample(k));
    const bool active = out.t_s >= 0.1 - 1e-12 && out.t_s < 0.2 - 1e-12;
    if (std::isnan(out.y[ch::kQ])) ++nan_q;
    EXPECT_EQ(std::isnan(out.y[ch::kQ]), active) << k;
    EXPECT_FALSE(std::isnan(out.y[ch::kP]));
  }
  EXPECT_EQ(nan_q, 20);  // probability 1: back-to-back bursts over the 20 samples of the window
}

TEST(SensorFaults, StuckChannelKeepsItsValueAtTheStart) {
  NoiseConfig c = quiet();
  c.faults.fault[2] = fault(FaultKind::kStuck, 1u << ch::kAlpha, 0.05, 0.1);
  c.faults.used[2] = true;
  NoiseInjector n(c);
  for (int k = 0; k < 40; ++k) {
    const SensorSample out = n.step(rampSample(k));
    const double clean = rampSample(k).y[ch::kAlpha];
    if (k >= 10 && k < 20) EXPECT_EQ(out.y[ch::kAlpha], rampSample(10).y[ch::kAlpha]) << k;
    else EXPECT_EQ(out.y[ch::kAlpha], clean) << k;
  }
}

TEST(SensorFaults, BiasStepDelayAndSpikesChangeOnlyTheirChannels) {
  NoiseConfig c = quiet();
  SensorFault bias = fault(FaultKind::kBias, 1u << ch::kP, 0.0, 1.0);
  bias.magnitude = 0.5;
  SensorFault delay = fault(FaultKind::kDelay, 1u << ch::kBeta, 0.0, 1.0);
  delay.delay_samples = 4;
  SensorFault spike = fault(FaultKind::kSpike, 1u << ch::kR, 0.0, 1.0);
  spike.probability = 0.5;
  spike.magnitude = 2.0;
  c.faults.fault[0] = bias;
  c.faults.fault[1] = delay;
  c.faults.fault[3] = spike;
  c.faults.used[0] = c.faults.used[1] = c.faults.used[3] = true;
  NoiseInjector n(c);
  int spikes = 0;
  for (int k = 0; k < 200; ++k) {
    const SensorSample out = n.step(rampSample(k));
    EXPECT_DOUBLE_EQ(out.y[ch::kP], rampSample(k).y[ch::kP] + 0.5);
    EXPECT_EQ(out.y[ch::kBeta], rampSample(std::max(0, k - 4)).y[ch::kBeta]);
    const double d = out.y[ch::kR] - rampSample(k).y[ch::kR];
    EXPECT_TRUE(d == 0.0 || std::abs(std::abs(d) - 2.0) < 1e-12) << d;
    spikes += d != 0.0;
    EXPECT_EQ(out.y[ch::kAlpha], rampSample(k).y[ch::kAlpha]);
  }
  EXPECT_GT(spikes, 70);
  EXPECT_LT(spikes, 130);
}

TEST(SensorFaults, DriftRampsFromItsStartAndNoiseAddsItsStd) {
  NoiseConfig c = quiet();
  SensorFault drift = fault(FaultKind::kDrift, 1u << ch::kBeta, 0.5, 10.0);
  drift.magnitude = 0.02;  // rad/s
  SensorFault noise = fault(FaultKind::kNoise, 1u << ch::kQ, 0.0, 100.0);
  noise.magnitude = 0.1;
  c.faults.fault[0] = drift;
  c.faults.fault[4] = noise;
  c.faults.used[0] = c.faults.used[4] = true;
  NoiseInjector n(c);
  double sum = 0, sum2 = 0;
  const int kN = 20000;
  for (int k = 0; k < kN; ++k) {
    const SensorSample out = n.step(rampSample(k));
    const double t = rampSample(k).t_s;
    const double ramp = t >= 0.5 && t < 10.0 ? 0.02 * (t - 0.5) : 0.0;
    EXPECT_NEAR(out.y[ch::kBeta], rampSample(k).y[ch::kBeta] + ramp, 1e-12) << k;
    EXPECT_EQ(out.y[ch::kAlpha], rampSample(k).y[ch::kAlpha]);
    const double d = out.y[ch::kQ] - rampSample(k).y[ch::kQ];
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / kN, sd = std::sqrt(sum2 / kN - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.1 / std::sqrt(kN));
  EXPECT_NEAR(sd, 0.1, 0.1 * 0.03);
}

TEST(SensorFaults, ADelayedChannelKeepsItsNoise) {
  // GIVEN noise on alpha and 4 more samples of delay on it
  NoiseConfig c = quiet();
  c.switch_on_s = 0.0;
  SensorFault delay = fault(FaultKind::kDelay, 1u << ch::kAlpha, 0.0, 100.0);
  delay.delay_samples = 4;
  NoiseConfig d = c;
  d.faults.fault[0] = delay;
  d.faults.used[0] = true;
  NoiseInjector plain(c), late(d);
  for (int k = 0; k < 100; ++k) {
    const SensorSample a = plain.step(rampSample(k)), b = late.step(rampSample(k));
    // THEN it reads the clean value 4 samples older plus this sample's noise and bias (the same draw)
    const double shift = rampSample(std::max(0, k - 4)).y[ch::kAlpha] - rampSample(k).y[ch::kAlpha];
    EXPECT_NEAR(b.y[ch::kAlpha], a.y[ch::kAlpha] + shift, 1e-12) << k;
  }
}

TEST(SensorFaults, NegativeNoiseStdIsRefused) {
  SensorFault f = fault(FaultKind::kNoise, 1u << ch::kAlpha, 0, 1);
  f.magnitude = -0.1;
  ASSERT_NE(faultProblem(f, ch::kCount, 63), nullptr);
  EXPECT_NE(std::string(faultProblem(f, ch::kCount, 63)).find("magnitude"), std::string::npos);
  f.kind = FaultKind::kDrift;
  EXPECT_EQ(faultProblem(f, ch::kCount, 63), nullptr);  // a drift may go either way
}

TEST(SensorFaults, FaultsNeverChangeTheNoiseSequence) {
  NoiseConfig plain;
  NoiseConfig with = plain;
  with.faults.fault[0] = fault(FaultKind::kSpike, 1u << ch::kH, 0.0, 1e9);
  with.faults.fault[0].probability = 0.3;
  with.faults.fault[0].magnitude = 1.0;
  with.faults.used[0] = true;
  NoiseInjector a(plain), b(with);
  for (int k = 0; k < 3000; ++k) {
    const SensorSample x = a.step(rampSample(k)), y = b.step(rampSample(k));
    EXPECT_EQ(x.y.head<5>(), y.y.head<5>()) << k;  // alpha..r untouched, bit for bit
  }
}

TEST(SensorFaults, BadFaultsAreRefusedNamingTheField) {
  SensorFault f = fault(FaultKind::kDelay, 1u << ch::kAlpha, 0, 1);
  f.delay_samples = 70;
  EXPECT_NE(faultProblem(f, ch::kCount, 63), nullptr);
  f.delay_samples = 3;
  EXPECT_EQ(faultProblem(f, ch::kCount, 63), nullptr);
  f.channels = 1u << 20;
  EXPECT_NE(faultProblem(f, ch::kCount, 63), nullptr);
  // the last channel of the sample is allowed, the first beyond it is not
  f.channels = 1u << (ch::kCount - 1);
  EXPECT_EQ(faultProblem(f, ch::kCount, 63), nullptr);
  f.channels = 1u << ch::kCount;
  EXPECT_NE(faultProblem(f, ch::kCount, 63), nullptr);
  // an empty interval [start, start) is refused: a fault acts over start <= t < end
  f.channels = 1u << ch::kAlpha;
  f.start_s = 2.0;
  f.end_s = 2.0;
  EXPECT_NE(faultProblem(f, ch::kCount, 63), nullptr);
  f.end_s = 2.005;
  EXPECT_EQ(faultProblem(f, ch::kCount, 63), nullptr);
  NoiseConfig c = quiet();
  c.faults.fault[0] = fault(FaultKind::kDropout, 1, 0, 1);
  c.faults.fault[0].probability = 2;
  c.faults.used[0] = true;
  EXPECT_THROW(NoiseInjector{c}, std::invalid_argument);
}

TEST(EkfGaps, PredictsThroughAGapThenGoesInvalidAndRestarts) {
  ClosedLoopConfig c;
  Ekf ekf(c.ekf, c.plant.airframe);
  SensorSample s = rampSample(0);
  s.y.setZero();
  s.y[ch::kV] = 22;
  for (int k = 0; k < 200; ++k) ekf.step(s);  // settled: P at its filtered steady state
  const double p0 = ekf.output().P_diag.sum();
  // WHEN measurements stop, THEN the covariance grows and the estimate stays valid for max_predict_s
  for (int i = 0; i < 10; ++i) {
    const EkfOutput& e = ekf.predict();
    EXPECT_TRUE(e.valid) << i;
    EXPECT_FALSE(e.updated);
  }
  EXPECT_GT(ekf.output().P_diag.sum(), p0);
  EXPECT_FALSE(ekf.predict().valid);  // the 11th: past 0.05 s
  // and the next measurement restarts the filter from it
  s.y[ch::kAlpha] = 0.1;
  const EkfOutput& e = ekf.step(s);
  EXPECT_TRUE(e.valid);
  EXPECT_EQ(e.x_hat[xf::kAlpha], 0.1);
}

TEST(EkfGaps, NisGateRejectsASpikeAndCountsIt) {
  ClosedLoopConfig c;
  Ekf ekf(c.ekf, c.plant.airframe);
  SensorSample s = rampSample(0);
  s.y.setZero();
  s.y[ch::kV] = 22;
  for (int k = 0; k < 100; ++k) ekf.step(s);
  const Vec5 before = ekf.output().x_hat;
  SensorSample spike = s;
  spike.y[ch::kQ] = deg2rad(90);  // 18 sigma
  const EkfOutput& e = ekf.step(spike);
  EXPECT_TRUE(e.outlier);
  EXPECT_FALSE(e.updated);
  EXPECT_EQ(e.outliers, 1u);
  EXPECT_GT(e.nis, c.ekf.nis_gate);
  EXPECT_LT(std::abs(e.x_hat[xf::kQ] - before[xf::kQ]), deg2rad(1));
  EXPECT_FALSE(ekf.step(s).outlier);
}

TEST(EkfGaps, PersistentOutliersRestartTheFilterFromTheMeasurement) {
  ClosedLoopConfig c;
  Ekf ekf(c.ekf, c.plant.airframe);
  SensorSample s = rampSample(0);
  s.y.setZero();
  s.y[ch::kV] = 22;
  for (int k = 0; k < 50; ++k) ekf.step(s);
  s.y[ch::kQ] = deg2rad(60);  // a real jump the filter does not believe
  for (int k = 0; k < c.ekf.nis_reset_after; ++k) EXPECT_TRUE(ekf.step(s).outlier) << k;
  const EkfOutput& e = ekf.step(s);
  EXPECT_FALSE(e.outlier);
  EXPECT_EQ(e.x_hat[xf::kQ], deg2rad(60));
}

}  // namespace
}  // namespace fcs
