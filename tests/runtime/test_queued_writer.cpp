// QueuedWriter's publisher thread over a test sink (no DDS participant): the
// executor thread queues, the publisher thread makes every sink call, in order,
// each sample complete; a full ring drops and counts; destruction drains.
#include "fcs/runtime/queued_writer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace {

struct Msg {
  std::array<std::uint64_t, 24> v{};
};

Msg filled(std::uint64_t x) {
  Msg m;
  m.v.fill(x);
  return m;
}

/// What the sink saw; outlives the writer, read after it is destroyed (thread joined).
struct Log {
  std::vector<std::uint64_t> values;
  int torn = 0;
  std::thread::id thread;
  bool one_thread = true;
  // Optional gate: write() blocks until opened.
  std::mutex m;
  std::condition_variable cv;
  bool gated = false;
  std::atomic<int> blocked{0};
  void open() {
    {
      std::lock_guard<std::mutex> lock(m);
      gated = false;
    }
    cv.notify_all();
  }
};

struct TestSink {
  Log& log;
  explicit TestSink(Log& l) : log(l) {}
  bool write(Msg& msg) {
    {
      std::unique_lock<std::mutex> lock(log.m);
      if (log.gated) {
        log.blocked++;
        log.cv.wait(lock, [this] { return !log.gated; });
      }
    }
    if (log.values.empty()) log.thread = std::this_thread::get_id();
    if (log.thread != std::this_thread::get_id()) log.one_thread = false;
    for (std::uint64_t x : msg.v)
      if (x != msg.v[0]) log.torn++;
    log.values.push_back(msg.v[0]);
    return true;
  }
  int matchedReaders() const { return 1; }
};

using Queued = fcs::runtime::QueuedWriter<Msg, void, TestSink>;

TEST(QueuedWriter, InlineWritesOnTheCallingThread) {
  Log log;
  {
    Queued w(false, 0, log);
    for (std::uint64_t i = 0; i < 10; ++i) {
      Msg m = filled(i);
      EXPECT_TRUE(w.write(m));
    }
    EXPECT_EQ(log.values.size(), 10u);  // already published, no thread in between
    EXPECT_EQ(w.matchedReaders(), 1);
  }
  EXPECT_EQ(log.thread, std::this_thread::get_id());
}

// Every accepted sample reaches the sink once, in order, complete, from one
// (the publisher) thread; refused ones (ring full) are counted as dropped.
TEST(QueuedWriter, ThreadedPublishesEverySampleInOrder) {
  constexpr std::uint64_t kSamples = 20000;
  Log log;
  std::uint64_t refused = 0, dropped = 0;
  std::vector<std::uint64_t> accepted;
  {
    Queued w(true, 0, log);
    for (std::uint64_t i = 0; i < kSamples; ++i) {
      Msg m = filled(i);
      if (w.write(m)) accepted.push_back(i);
      else refused++;
      if (i % 100 == 0) std::this_thread::yield();
    }
    dropped = w.dropped();
  }  // destruction drains the ring and joins the thread
  EXPECT_EQ(dropped, refused);
  EXPECT_EQ(log.values, accepted);
  EXPECT_EQ(log.torn, 0);
  EXPECT_TRUE(log.one_thread);
  EXPECT_NE(log.thread, std::this_thread::get_id());
}

// The sink blocks (DDS stalled): the ring fills, further writes are refused
// and counted; once the sink runs again everything queued is published.
TEST(QueuedWriter, FullRingDropsThenDrains) {
  constexpr std::uint64_t kSamples = 300;
  Log log;
  log.gated = true;
  std::uint64_t refused = 0, dropped = 0;
  std::vector<std::uint64_t> accepted;
  {
    Queued w(true, 0, log);
    Msg first = filled(0);
    ASSERT_TRUE(w.write(first));
    accepted.push_back(0);
    while (log.blocked.load() == 0) std::this_thread::yield();  // the thread holds sample 0 in the sink
    for (std::uint64_t i = 1; i < kSamples; ++i) {
      Msg m = filled(i);
      if (w.write(m)) accepted.push_back(i);
      else refused++;
    }
    dropped = w.dropped();
    log.open();
  }
  EXPECT_EQ(dropped, refused);
  EXPECT_EQ(accepted.size(), 65u);  // the one in the sink + a full ring of 64
  EXPECT_EQ(log.values, accepted);
  EXPECT_EQ(log.torn, 0);
}

// Destroyed right after queueing: nothing queued is lost.
TEST(QueuedWriter, DestructionDrainsTheQueue) {
  for (int round = 0; round < 50; ++round) {
    Log log;
    {
      Queued w(true, 0, log);
      for (std::uint64_t i = 0; i < 40; ++i) {
        Msg m = filled(i);
        ASSERT_TRUE(w.write(m));
      }
    }
    ASSERT_EQ(log.values.size(), 40u) << "round " << round;
    EXPECT_EQ(log.values.back(), 39u);
  }
}

}  // namespace
