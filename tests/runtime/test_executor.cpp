// The executor stopped from another thread (the signal handler's stop flag):
// input-driven and timer-driven runs end cleanly, with at most one poll after
// the stop is set; the listener -> box -> executor hand-off stays consistent.
#include "fcs/runtime/executor.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "fcs/runtime/clock.hpp"
#include "fcs/runtime/latest_box.hpp"

namespace {

using fcs::runtime::Drive;
using fcs::runtime::Event;
using fcs::runtime::Executor;
using fcs::runtime::ExecutorConfig;
using fcs::runtime::LatestBox;
using fcs::runtime::RunMode;
using fcs::runtime::Stamped;
using fcs::runtime::Wakeup;

struct Sample {
  std::array<std::int64_t, 16> v{};
};

ExecutorConfig config(RunMode mode, Drive drive) {
  ExecutorConfig c;
  c.mode = mode;
  c.drive = drive;
  c.period_s = 0.001;
  c.lockstep_wait_s = 0.01;
  c.warmup_iterations = 10;  // the allocation counting path runs too
  return c;
}

/// Counts polls by event, and those that came after the stop flag was set.
struct PollCounter {
  const std::atomic<bool>& stop;
  std::atomic<std::uint64_t> inputs{0}, deadlines{0}, after_stop{0};
  bool poll(Event e) {
    if (stop.load()) after_stop++;
    (e == Event::kInput ? inputs : deadlines)++;
    return true;
  }
  std::uint64_t total() const { return inputs.load() + deadlines.load(); }
};

/// Sets stop once cond() holds (checked every millisecond), as the signal handler would.
template <class Cond>
std::thread stopWhen(std::atomic<bool>& stop, Cond cond) {
  return std::thread([&stop, cond] {
    while (!cond()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    stop.store(true);
  });
}

// A listener thread stores samples 1..N and notifies (NodeContext::storeIn);
// the executor reads the box on each input. Stopped once the last one was read.
TEST(Executor, InputDrivenHandOffThenStop) {
  for (RunMode mode : {RunMode::kLockstep, RunMode::kRealtime}) {
    SCOPED_TRACE(mode == RunMode::kLockstep ? "lockstep" : "realtime");
    constexpr std::int64_t kSamples = 3000;
    std::atomic<bool> stop{false};
    Wakeup wakeup;
    LatestBox<Sample> box;
    Executor executor(config(mode, Drive::kInput), wakeup, stop);
    std::atomic<std::int64_t> last_read{0};
    std::atomic<int> bad{0};
    std::atomic<std::uint64_t> inputs{0}, after_stop{0};

    std::thread listener([&] {
      for (std::int64_t i = 1; i <= kSamples; ++i) {
        Sample s;
        s.v.fill(i);
        box.write(s, fcs::runtime::monotonicNs());
        wakeup.notify();
        if (i % 16 == 0) std::this_thread::yield();
      }
    });
    std::thread stopper = stopWhen(stop, [&] { return last_read.load() == kSamples; });
    executor.run([&](Event e) {
      if (stop.load()) after_stop++;
      if (e == Event::kInput) inputs++;
      const Stamped<Sample>& in = box.read();
      for (std::int64_t x : in.value.v)
        if (x != static_cast<std::int64_t>(in.count)) bad++;
      if (static_cast<std::int64_t>(in.count) < last_read.load()) bad++;
      last_read.store(static_cast<std::int64_t>(in.count));
      return true;
    });
    listener.join();
    stopper.join();
    EXPECT_EQ(bad.load(), 0);
    EXPECT_EQ(last_read.load(), kSamples);
    EXPECT_GE(inputs.load(), 1u);
    EXPECT_LE(after_stop.load(), 1u) << "polls went on after the stop";
    EXPECT_EQ(executor.stats().wakeups.load(), inputs.load() + executor.stats().deadlines.load());
  }
}

// No input ever comes: the deadline polls run, and a stop from another thread ends the run.
TEST(Executor, InputDrivenWithoutInputStops) {
  std::atomic<bool> stop{false};
  Wakeup wakeup;
  Executor executor(config(RunMode::kLockstep, Drive::kInput), wakeup, stop);
  PollCounter polls{stop};
  std::thread stopper = stopWhen(stop, [&] { return polls.deadlines.load() >= 5; });
  executor.run([&](Event e) { return polls.poll(e); });
  stopper.join();
  EXPECT_EQ(polls.inputs.load(), 0u);
  EXPECT_GE(polls.deadlines.load(), 5u);
  EXPECT_LE(polls.after_stop.load(), 1u);
  EXPECT_EQ(executor.stats().deadlines.load(), polls.deadlines.load());
}

// Realtime timer drive (plant, reference): stopped from another thread after some ticks.
TEST(Executor, TimerDrivenStopsFromAnotherThread) {
  std::atomic<bool> stop{false};
  Wakeup wakeup;
  Executor executor(config(RunMode::kRealtime, Drive::kTimer), wakeup, stop);
  PollCounter polls{stop};
  std::thread stopper = stopWhen(stop, [&] { return polls.total() >= 30; });
  executor.run([&](Event e) { return polls.poll(e); });
  stopper.join();
  EXPECT_EQ(polls.inputs.load(), 0u);
  EXPECT_GE(polls.deadlines.load(), 30u);
  EXPECT_LE(polls.after_stop.load(), 1u);
  EXPECT_EQ(executor.stats().wakeups.load(), polls.total());
  EXPECT_NE(executor.lateness().summary(), "no samples");
}

// A notify from another thread does not disturb the timer drive (it never waits on the Wakeup).
TEST(Executor, TimerDrivenIgnoresNotifies) {
  std::atomic<bool> stop{false};
  Wakeup wakeup;
  Executor executor(config(RunMode::kRealtime, Drive::kTimer), wakeup, stop);
  PollCounter polls{stop};
  std::thread noise([&] {
    while (!stop.load()) {
      wakeup.notify();
      std::this_thread::yield();
    }
  });
  std::thread stopper = stopWhen(stop, [&] { return polls.total() >= 10; });
  executor.run([&](Event e) { return polls.poll(e); });
  stopper.join();
  noise.join();
  EXPECT_EQ(polls.inputs.load(), 0u);
  EXPECT_LE(polls.after_stop.load(), 1u);
}

// poll returning false ends the run at once, in every mode.
TEST(Executor, PollFalseEndsRun) {
  for (const auto& [mode, drive] : {std::pair{RunMode::kLockstep, Drive::kInput},
                                    std::pair{RunMode::kRealtime, Drive::kInput},
                                    std::pair{RunMode::kRealtime, Drive::kTimer}}) {
    std::atomic<bool> stop{false};
    Wakeup wakeup;
    Executor executor(config(mode, drive), wakeup, stop);
    int polls = 0;
    std::thread notifier([&] {
      for (int i = 0; i < 50; ++i) wakeup.notify();
    });
    executor.run([&](Event) { return ++polls < 20; });
    notifier.join();
    EXPECT_EQ(polls, 20);
    EXPECT_EQ(executor.stats().wakeups.load(), 20u);
  }
}

}  // namespace
