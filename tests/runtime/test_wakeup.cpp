// Wakeup across threads: a notify is never lost, whether it comes before or
// during the wait, and the executor learns when the batch's first one came.
#include "fcs/runtime/wakeup.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "fcs/runtime/clock.hpp"

namespace {

using fcs::runtime::monotonicNs;
using fcs::runtime::Wakeup;
using Clock = std::chrono::steady_clock;

// Far longer than any scheduling delay: returning false within it means a lost notify.
constexpr auto kHang = std::chrono::seconds(20);

TEST(Wakeup, NotifyBeforeWaitIsKept) {
  Wakeup w;
  const std::int64_t before = monotonicNs();
  w.notify();
  const std::int64_t after = monotonicNs();
  w.notify();  // same batch: the first one's time is reported
  std::int64_t at = -1;
  EXPECT_TRUE(w.waitUntil(Clock::now() + kHang, &at));
  EXPECT_GE(at, before);
  EXPECT_LE(at, after);
  // The batch is consumed: without a new notify the wait runs out.
  EXPECT_FALSE(w.waitUntil(Clock::now() - std::chrono::seconds(1)));
}

TEST(Wakeup, PastDeadlineWithoutNotifyReturnsFalse) {
  Wakeup w;
  std::int64_t at = 42;
  EXPECT_FALSE(w.waitUntil(Clock::now() - std::chrono::milliseconds(1), &at));
  EXPECT_EQ(at, 42);  // untouched when not notified
}

// Ping-pong: each round the other thread waits for one notify; a lost one
// would leave it waiting kHang and fail the round.
TEST(Wakeup, PingPongNoLostWakeup) {
  constexpr int kRounds = 2000;
  Wakeup ping, pong;
  std::atomic<int> lost{0};
  std::thread echo([&] {
    for (int i = 0; i < kRounds; ++i) {
      if (!ping.waitUntil(Clock::now() + kHang)) lost++;
      pong.notify();
    }
  });
  int lost_here = 0;
  for (int i = 0; i < kRounds; ++i) {
    ping.notify();
    if (!pong.waitUntil(Clock::now() + kHang)) lost_here++;
  }
  echo.join();
  EXPECT_EQ(lost.load(), 0);
  EXPECT_EQ(lost_here, 0);
}

// Several producers bump a counter and notify; the consumer must see every
// increment through some wake-up (notifies may coalesce, never vanish).
TEST(Wakeup, ProducersNeverLeaveTheConsumerAsleep) {
  constexpr int kProducers = 3, kEach = 5000;
  Wakeup w;
  std::atomic<int> produced{0};
  std::thread producers[kProducers];
  for (auto& t : producers)
    t = std::thread([&] {
      for (int i = 0; i < kEach; ++i) {
        produced.fetch_add(1);
        w.notify();
        if (i % 64 == 0) std::this_thread::yield();
      }
    });
  int seen = 0, wakeups = 0;
  bool timed_out = false;
  while (seen < kProducers * kEach) {
    if (!w.waitUntil(Clock::now() + kHang)) {
      timed_out = true;
      break;
    }
    ++wakeups;
    const int now = produced.load();
    ASSERT_GE(now, seen);
    seen = now;
  }
  for (auto& t : producers) t.join();
  EXPECT_FALSE(timed_out) << "seen " << seen << " of " << kProducers * kEach;
  EXPECT_EQ(seen, kProducers * kEach);
  EXPECT_LE(wakeups, kProducers * kEach);
}

}  // namespace
