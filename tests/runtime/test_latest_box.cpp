// LatestBox: one writer thread, one reader thread. Every read must be one
// complete sample (all fields from the same write) and counts never go back.
#include "fcs/runtime/latest_box.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

namespace {

using fcs::runtime::LatestBox;
using fcs::runtime::Stamped;

/// Wide enough that a torn copy (half old, half new) would show.
struct Wide {
  std::array<std::uint64_t, 32> v{};
};

Wide filled(std::uint64_t x) {
  Wide w;
  w.v.fill(x);
  return w;
}

/// The fields of one read agree: value, receive time and count are all the write's number.
void expectConsistent(const Stamped<Wide>& s) {
  for (std::uint64_t x : s.value.v) ASSERT_EQ(x, s.value.v[0]);
  ASSERT_EQ(static_cast<std::uint64_t>(s.receive_ns), s.value.v[0]);
  ASSERT_EQ(s.count, s.value.v[0]);
}

TEST(LatestBox, EmptyThenNewest) {
  LatestBox<Wide> box;
  EXPECT_EQ(box.read().count, 0u);
  box.write(filled(1), 1);
  box.write(filled(2), 2);
  const Stamped<Wide>& s = box.read();
  EXPECT_EQ(s.count, 2u);
  EXPECT_EQ(s.value.v[31], 2u);
  EXPECT_EQ(s.receive_ns, 2);
  EXPECT_EQ(box.read().count, 2u);  // no new write: the same sample again
}

// The writer stores 1..N (value, stamp and count all equal to the write's
// number) as fast as it can; the reader checks each read while it runs.
TEST(LatestBox, ConcurrentReadsAreCompleteAndInOrder) {
  constexpr std::uint64_t kWrites = 200000;
  LatestBox<Wide> box;
  std::atomic<bool> go{false};
  std::thread writer([&] {
    while (!go.load()) std::this_thread::yield();
    for (std::uint64_t i = 1; i <= kWrites; ++i) box.write(filled(i), static_cast<std::int64_t>(i));
  });
  go.store(true);
  std::uint64_t last = 0, distinct = 0;
  while (last < kWrites) {
    const Stamped<Wide>& s = box.read();
    expectConsistent(s);
    ASSERT_GE(s.count, last) << "a read went back in time";
    if (s.count != last) ++distinct;
    last = s.count;
  }
  writer.join();
  EXPECT_EQ(box.read().count, kWrites);  // the last write is never lost
  EXPECT_GE(distinct, 1u);
}

// A reader faster than the writer: each write is seen (at most once as new),
// in order, including the last.
TEST(LatestBox, SlowWriterEveryWriteSeen) {
  constexpr std::uint64_t kWrites = 500;
  LatestBox<Wide> box;
  std::atomic<std::uint64_t> acked{0};
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kWrites; ++i) {
      box.write(filled(i), static_cast<std::int64_t>(i));
      while (acked.load(std::memory_order_acquire) < i) std::this_thread::yield();
    }
  });
  std::uint64_t expected = 1;
  while (expected <= kWrites) {
    const Stamped<Wide>& s = box.read();
    expectConsistent(s);
    if (s.count == 0) continue;
    ASSERT_TRUE(s.count == expected || s.count == expected - 1) << "count " << s.count << ", expected " << expected;
    if (s.count == expected) acked.store(expected++, std::memory_order_release);
  }
  writer.join();
}

}  // namespace
