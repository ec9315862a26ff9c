// Which writer of a single-writer topic a consumer follows (writer_arbiter.hpp), in
// simulated time: the incumbent keeps it against an equal, a stronger one takes it at
// once, a standby after the owner's lease, an equal only once the owner is lost.
#include "fcs/core/writer_arbiter.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using fcs::ArbiterConfig;
using fcs::WriterArbiter;
using fcs::WriterId;
using V = WriterArbiter::Verdict;

WriterId writer(std::uint8_t n) {
  WriterId w{};
  w[0] = n;
  w[15] = n;
  return w;
}

constexpr double kTs = 0.005;
constexpr std::uint16_t kPrimary = 2, kStandby = 1;

ArbiterConfig realtime() {
  ArbiterConfig c;
  c.standby_lease_s = 1.5 * kTs;
  c.owner_lost_s = 0.5;
  return c;
}

// GIVEN a controller flying (writer A) WHEN a second one of the same strength (B) joins
// and sends every period for 5 s THEN every sample of B is refused and A keeps command.
TEST(WriterArbiter, SecondEqualWriterNeverTakesCommandFromALiveOwner) {
  WriterArbiter a(realtime());
  const WriterId A = writer(1), B = writer(2);
  EXPECT_EQ(a.admit(A, kPrimary, 0, 0.0), V::kTakeOver);
  int refused = 0;
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * kTs;
    EXPECT_EQ(a.admit(A, kPrimary, k, t), V::kOwner);
    if (a.admit(B, kPrimary, k, t + 0.001) == V::kForeign) ++refused;
  }
  EXPECT_EQ(refused, 1000);
  EXPECT_EQ(a.foreignSamples(), 1000u);
  EXPECT_EQ(a.owner(), A);
  EXPECT_EQ(a.takeOvers(), 0u);
}

// A primary stalls for 20 ms (4 periods) while an equal second writer sends: shorter than
// owner_lost_s, so the second writer still does not take over.
TEST(WriterArbiter, EqualWriterWaitsForTheOwnerToBeLost) {
  WriterArbiter a(realtime());
  const WriterId A = writer(1), B = writer(2);
  a.admit(A, kPrimary, 0, 0.0);
  for (int k = 1; k <= 4; ++k) EXPECT_EQ(a.admit(B, kPrimary, k, k * kTs), V::kForeign);
  EXPECT_EQ(a.admit(A, kPrimary, 5, 5 * kTs), V::kOwner);
  // A is gone (killed; its DDS lease has not run out yet): B, a restarted node, takes over after 0.5 s
  double t = 5 * kTs;
  V v = V::kForeign;
  while (v == V::kForeign) {
    t += kTs;
    v = a.admit(B, kPrimary, std::lround(t / kTs), t);
  }
  EXPECT_EQ(v, V::kTakeOver);
  EXPECT_GT(t - 5 * kTs, 0.5);
  EXPECT_LE(t - 5 * kTs, 0.5 + kTs);
  EXPECT_EQ(a.owner(), B);
}

// GIVEN a primary and a warm standby sending every period WHEN the primary falls silent
// THEN the standby's first sample more than 1.5 periods after the primary's last is used (its
// second one after it: 2 periods); WHEN the primary comes back THEN the standby keeps command
// (non-revertive), and the primary takes it again only once the standby is lost (0.5 s silent).
TEST(WriterArbiter, StandbyTakesOverAfterTheLeaseAndKeepsCommandWhenThePrimaryReturns) {
  WriterArbiter a(realtime());
  const WriterId P = writer(1), S = writer(2);
  a.admit(P, kPrimary, 0, 0.0);
  int k = 1;
  for (; k <= 100; ++k) {
    EXPECT_EQ(a.admit(P, kPrimary, k, k * kTs), V::kOwner);
    EXPECT_EQ(a.admit(S, kStandby, k, k * kTs + 0.0002), V::kForeign);
  }
  const double last_primary = (k - 1) * kTs;
  double used_at = 0.0;
  for (; used_at == 0.0; ++k)
    if (a.admit(S, kStandby, k, k * kTs + 0.0002) == V::kTakeOver) used_at = k * kTs + 0.0002;
  EXPECT_GT(used_at - last_primary, 1.5 * kTs);
  EXPECT_LE(used_at - last_primary, 2 * kTs + 0.0002);
  for (int n = 0; n < 1000; ++n, ++k) {  // the primary is back for 5 s: the standby keeps command
    EXPECT_EQ(a.admit(S, kStandby, k, k * kTs), V::kOwner);
    EXPECT_EQ(a.admit(P, kPrimary, k, k * kTs + 0.001), V::kForeign);
  }
  // the standby falls silent: the displaced primary takes over once it is lost, not after 1.5 periods
  double back = 0.0;
  for (const double silent_from = k * kTs; back == 0.0; ++k)
    if (a.admit(P, kPrimary, k, k * kTs + 0.001) == V::kTakeOver) back = k * kTs + 0.001 - silent_from;
  EXPECT_GT(back, 0.5 - kTs);
  EXPECT_LE(back, 0.5 + kTs);
  EXPECT_EQ(a.takeOvers(), 2u);
}

// GIVEN a primary and a warm standby sending every period WHEN one measurement comes 3.5 ms
// late to both (so the primary's silence passes the 1.5-period lease) and the standby's
// command of that step reaches the consumer first THEN it is refused: the primary missed no
// step (seen in dds_standby: the standby then flew the rest of the flight, non-revertive);
// the primary's command of the step, 0.1 ms later, is the owner's.
TEST(WriterArbiter, AStandbyDoesNotTakeOverWhenBothWritersWaitedForALateInput) {
  WriterArbiter a(realtime());
  const WriterId P = writer(1), S = writer(2);
  int k = 0;
  for (; k <= 100; ++k) {
    EXPECT_EQ(a.admit(P, kPrimary, k, k * kTs), k == 0 ? V::kTakeOver : V::kOwner);
    EXPECT_EQ(a.admit(S, kStandby, k, k * kTs + 0.0002), V::kForeign);
  }
  const double late = k * kTs + 0.0035;  // 8.5 ms after the last: 1.7 periods
  EXPECT_EQ(a.admit(S, kStandby, k, late), V::kForeign);
  EXPECT_EQ(a.admit(P, kPrimary, k, late + 0.0001), V::kOwner);
  EXPECT_EQ(a.takeOvers(), 0u);
}

// A standby that sent first (realtime start) gives way to the primary's first sample.
TEST(WriterArbiter, StrongerWriterTakesOverAtOnce) {
  WriterArbiter a(realtime());
  EXPECT_EQ(a.admit(writer(2), kStandby, 0, 0.0), V::kTakeOver);
  EXPECT_EQ(a.admit(writer(1), kPrimary, 0, 0.001), V::kTakeOver);
  EXPECT_EQ(a.admit(writer(2), kStandby, 1, 0.002), V::kForeign);
}

// An owner that left (DDS unmatched) is replaced by the next sample's writer at once.
TEST(WriterArbiter, OwnerThatLeftIsReplacedAtOnce) {
  WriterArbiter a(realtime());
  a.admit(writer(1), kPrimary, 0, 0.0);
  EXPECT_EQ(a.admit(writer(2), kPrimary, 0, 0.001), V::kForeign);
  a.left(writer(1));
  EXPECT_EQ(a.admit(writer(2), kPrimary, 1, 0.002), V::kTakeOver);
}

// GIVEN lockstep with a primary and a standby matched WHEN the standby's sample of a step
// comes first THEN it is refused (however long the primary takes: no time in lockstep), and
// the primary's is used; once the primary left, the standby takes over.
TEST(WriterArbiter, LockstepNeverUsesAStandbyWhileAStrongerWriterIsMatched) {
  ArbiterConfig c;
  c.lockstep = true;
  WriterArbiter a(c);
  const WriterId P = writer(1), S = writer(2);
  a.matched(S, kStandby);
  a.matched(P, kPrimary);
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(a.admit(S, kStandby, k, 1000.0 * k), V::kForeign) << k;
    EXPECT_EQ(a.admit(P, kPrimary, k, 1000.0 * k + 1), k == 0 ? V::kTakeOver : V::kOwner) << k;
  }
  a.left(P);
  EXPECT_EQ(a.admit(S, kStandby, 100, 1e6), V::kTakeOver);
}

// Nine writers: the oldest non-owner entry makes room, the owner stays.
TEST(WriterArbiter, ManyWritersKeepTheOwner) {
  WriterArbiter a(realtime());
  a.admit(writer(1), kPrimary, 0, 0.0);
  for (std::uint8_t n = 2; n < 30; ++n) EXPECT_EQ(a.admit(writer(n), kPrimary, n, 0.001 * n), V::kForeign);
  EXPECT_EQ(a.admit(writer(1), kPrimary, 10, 0.05), V::kOwner);
}

}  // namespace
