// Sample validation: what is accepted, what is rejected and why (validation.hpp).
#include <gtest/gtest.h>

#include <limits>
#include <utility>

#include "fcs/core/validation.hpp"

namespace fcs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::int64_t kNow = 1'700'000'000'000'000'000;

SensorSample level() {
  SensorSample s;
  s.t_s = 1.0;
  s.y[ch::kAlpha] = deg2rad(3);
  s.y[ch::kV] = 20;
  s.y[ch::kH] = 100;
  s.thrust_N = 10;
  return s;
}

TEST(SampleValidation, PlausibleSensorSampleIsAccepted) { EXPECT_TRUE(checkSensor(level(), {}).ok()); }

TEST(SampleValidation, NaNOrInfInAnyChannelIsRejectedNamingIt) {
  for (int i = 0; i < ch::kCount; ++i) {
    for (double bad : {kNaN, kInf, -kInf}) {
      SensorSample s = level();
      s.y[i] = bad;
      const Verdict v = checkSensor(s, {});
      EXPECT_EQ(v.why, Rejection::kNotFinite) << sensorFieldName(i);
      EXPECT_EQ(v.field, i);
    }
  }
  SensorSample s = level();
  s.thrust_N = kNaN;
  EXPECT_EQ(checkSensor(s, {}).field, ch::kCount);
  EXPECT_STREQ(sensorFieldName(ch::kCount), "thrust_N");
}

TEST(SampleValidation, PhysicalRangesAreEnforcedAtTheirBounds) {
  const ValidationConfig c;
  SensorSample s = level();
  s.y[ch::kBeta] = c.alpha_beta_max_rad;  // the bound itself is allowed
  EXPECT_TRUE(checkSensor(s, c).ok());
  s.y[ch::kBeta] = -c.alpha_beta_max_rad * 1.0001;
  EXPECT_EQ(checkSensor(s, c).why, Rejection::kOutOfRange);
  EXPECT_EQ(checkSensor(s, c).field, ch::kBeta);
  s = level();
  s.y[ch::kQ] = 10.5;
  EXPECT_EQ(checkSensor(s, c).field, ch::kQ);
  s = level();
  s.y[ch::kServoE] = deg2rad(26);
  EXPECT_EQ(checkSensor(s, c).field, ch::kServoE);
  s = level();
  s.y[ch::kV] = -1;
  EXPECT_EQ(checkSensor(s, c).field, ch::kV);
}

TEST(SampleValidation, TwoSidedRangesAcceptBothOfTheirBoundsAndRejectJustOutside) {
  // GIVEN the channels with a [lo, hi] range: airspeed, altitude and thrust (0 N: motor off, a glide)
  const ValidationConfig c;
  struct Range {
    int field;
    double lo, hi;
  };
  const Range ranges[] = {{ch::kV, c.V_min_mps, c.V_max_mps},
                          {ch::kH, c.h_min_m, c.h_max_m},
                          {ch::kCount, 0.0, c.thrust_max_N}};
  const auto with = [](int field, double v) {
    SensorSample s = level();
    (field == ch::kCount ? s.thrust_N : s.y[field]) = v;
    return s;
  };
  for (const Range& r : ranges) {
    // WHEN a sample carries exactly a bound THEN it is accepted; a step beyond either bound is rejected naming it
    const double step = 1e-6 * (1.0 + r.hi - r.lo);
    EXPECT_TRUE(checkSensor(with(r.field, r.lo), c).ok()) << sensorFieldName(r.field) << " at " << r.lo;
    EXPECT_TRUE(checkSensor(with(r.field, r.hi), c).ok()) << sensorFieldName(r.field) << " at " << r.hi;
    for (const double v : {r.lo - step, r.hi + step}) {
      const Verdict verdict = checkSensor(with(r.field, v), c);
      EXPECT_EQ(verdict.why, Rejection::kOutOfRange) << sensorFieldName(r.field) << " at " << v;
      EXPECT_EQ(verdict.field, r.field) << sensorFieldName(r.field) << " at " << v;
    }
  }
}

TEST(SampleValidation, EverySymmetricallyBoundedChannelAcceptsItsBoundAndRejectsJustBeyondNamingIt) {
  // GIVEN each channel with a +-bound: alpha, beta, the three rates, phi, theta and the three servos
  const ValidationConfig c;
  const std::pair<int, double> bounds[] = {
      {ch::kAlpha, c.alpha_beta_max_rad}, {ch::kBeta, c.alpha_beta_max_rad}, {ch::kP, c.rate_max_radps},
      {ch::kQ, c.rate_max_radps},         {ch::kR, c.rate_max_radps},        {ch::kPhi, c.phi_max_rad},
      {ch::kTheta, c.theta_max_rad},      {ch::kServoA, c.surface_max_rad},  {ch::kServoE, c.surface_max_rad},
      {ch::kServoR, c.surface_max_rad}};
  for (const auto& [field, bound] : bounds) {
    for (const double sign : {1.0, -1.0}) {
      // WHEN one channel is at its bound THEN the sample is accepted; just beyond, it is rejected naming that channel
      SensorSample s = level();
      s.y[field] = sign * bound;
      EXPECT_TRUE(checkSensor(s, c).ok()) << sensorFieldName(field) << " at " << s.y[field];
      s.y[field] = sign * bound * (1.0 + 1e-6);
      const Verdict v = checkSensor(s, c);
      EXPECT_EQ(v.why, Rejection::kOutOfRange) << sensorFieldName(field) << " at " << s.y[field];
      EXPECT_EQ(v.field, field) << sensorFieldName(field) << " at " << s.y[field];
    }
  }
}

TEST(SampleValidation, EstimateCommandReferenceAndTimeChecks) {
  const ValidationConfig c;
  EkfOutput e;
  e.valid = true;
  EXPECT_TRUE(checkEstimate(e, 0.0, c).ok());
  e.P_diag[3] = -1e-9;
  EXPECT_EQ(checkEstimate(e, 0.0, c).field, 8);
  e.P_diag[3] = 0;
  e.nis = kNaN;
  EXPECT_EQ(checkEstimate(e, 0.0, c).why, Rejection::kNotFinite);
  EXPECT_STREQ(estimateFieldName(15), "nis");
  // the FDI's fields: five channels, causes up to kDelay
  e.nis = 0;
  e.isolated = 1u << 5;
  EXPECT_EQ(checkEstimate(e, 0.0, c).field, 17);
  e.isolated = 0x1f;
  e.isolation_cause[2] = static_cast<FdiTest>(9);
  EXPECT_EQ(checkEstimate(e, 0.0, c).field, 20);
  EXPECT_STREQ(estimateFieldName(20), "isolation_cause[2] (0..4)");
  e.isolation_cause[2] = FdiTest::kDelay;
  EXPECT_TRUE(checkEstimate(e, 0.0, c).ok());

  EXPECT_TRUE(checkCommand(Vec3(0.1, -0.4, 0.2), c).ok());
  EXPECT_EQ(checkCommand(Vec3(0.1, -0.5, 0.2), c).field, 1);
  EXPECT_EQ(checkCommand(Vec3(kNaN, 0, 0), c).why, Rejection::kNotFinite);

  EXPECT_TRUE(checkReference(Vec3(deg2rad(20), deg2rad(5), 0), 3.0, c).ok());
  EXPECT_EQ(checkReference(Vec3(0, deg2rad(31), 0), 3.0, c).field, att::kAlpha);
  EXPECT_EQ(checkTime(-0.005).why, Rejection::kOutOfRange);
  EXPECT_EQ(checkTime(kInf).why, Rejection::kNotFinite);
}

struct Stream {
  StreamCheck check;
  ValidationConfig config;
  bool offer(std::uint64_t seq, std::int64_t stamp_ns, bool realtime = true) {
    const SampleHeader h{static_cast<std::uint64_t>(stamp_ns), seq};
    if (!check.check(h, kNow, realtime, config).ok()) return false;
    check.accept(h);
    return true;
  }
};

TEST(StreamValidation, DuplicateAndRegressedSequenceNumbersAreRejected) {
  Stream s;
  EXPECT_TRUE(s.offer(5, kNow - 2'000'000));
  EXPECT_FALSE(s.offer(5, kNow - 2'000'000));  // redelivered
  const SampleHeader dup{static_cast<std::uint64_t>(kNow - 2'000'000), 5};
  EXPECT_EQ(s.check.check(dup, kNow, true, s.config).why, Rejection::kDuplicate);
  const SampleHeader old{static_cast<std::uint64_t>(kNow - 3'000'000), 4};
  EXPECT_EQ(s.check.check(old, kNow, true, s.config).why, Rejection::kSeqRegress);
  EXPECT_TRUE(s.offer(6, kNow - 1'000'000));
  EXPECT_EQ(s.check.resyncs(), 0u);
}

TEST(StreamValidation, RestartedWriterIsAcceptedAndCountedAsResync) {
  Stream s;
  EXPECT_TRUE(s.offer(900, kNow - 10'000'000));
  EXPECT_TRUE(s.offer(0, kNow - 1'000'000));  // seq from 0 again, stamped later: a new writer
  EXPECT_EQ(s.check.resyncs(), 1u);
  EXPECT_FALSE(s.offer(0, kNow - 1'000'000));  // and its sample redelivered
  EXPECT_TRUE(s.offer(1, kNow));
  EXPECT_EQ(s.check.resyncs(), 1u);
}

TEST(StreamValidation, FutureStampsAlwaysAndOldStampsInRealtimeAreRejected) {
  Stream s;
  const SampleHeader future{static_cast<std::uint64_t>(kNow + 100'000'000), 1};
  EXPECT_EQ(s.check.check(future, kNow, false, s.config).why, Rejection::kFromFuture);
  const SampleHeader old{static_cast<std::uint64_t>(kNow - 600'000'000), 1};
  EXPECT_EQ(s.check.check(old, kNow, true, s.config).why, Rejection::kTooOld);
  EXPECT_TRUE(s.check.check(old, kNow, false, s.config).ok());  // lockstep: age is not checked
}

}  // namespace
}  // namespace fcs
