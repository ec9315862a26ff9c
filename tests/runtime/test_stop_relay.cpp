// A stop request from a signal handler wakes a waiting executor at once (stop_relay.hpp):
// the handler only stores the flag and writes the self-pipe; the relay thread interrupts
// the Wakeup. Each case is its own process under ctest (a stop request is for good).
#include "fcs/runtime/stop_relay.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <thread>

#include "fcs/runtime/clock.hpp"
#include "fcs/runtime/executor.hpp"

namespace {

using fcs::runtime::Drive;
using fcs::runtime::Event;
using fcs::runtime::Executor;
using fcs::runtime::ExecutorConfig;
using fcs::runtime::monotonicNs;
using fcs::runtime::RunMode;
using fcs::runtime::StopSubscription;
using fcs::runtime::Wakeup;

std::atomic<bool> g_stop{false};

void onSignal(int) {  // what the nodes' handler does (node.cpp)
  g_stop.store(true);
  fcs::runtime::relayStopRequest();
}

/// Runs an input-driven executor that never gets input, raises SIGUSR1 from another thread
/// once it waits, and returns the ms from the signal to the end of run().
double msFromSignalToEnd(RunMode mode) {
  fcs::runtime::startStopRelay();
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGUSR1, &sa, nullptr);
  Wakeup wakeup;
  StopSubscription wakes(wakeup);
  ExecutorConfig c;
  c.mode = mode;
  c.drive = Drive::kInput;
  c.lockstep_wait_s = 30.0;  // far longer than the stop may take
  c.period_s = 20.0;         // realtime: the watchdog would come after 30 s
  Executor executor(c, wakeup, g_stop);
  std::atomic<std::int64_t> raised_ns{0};
  std::thread signaller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the executor is waiting by then
    raised_ns.store(monotonicNs());
    std::raise(SIGUSR1);
  });
  int polls = 0;
  executor.run([&](Event) { return ++polls < 1000; });
  const std::int64_t ended = monotonicNs();
  signaller.join();
  EXPECT_EQ(polls, 0) << "the stop came before any input or deadline";
  return static_cast<double>(ended - raised_ns.load()) * 1e-6;
}

// GIVEN an input-driven lockstep executor that receives nothing (waits 30 s per deadline)
// WHEN SIGUSR1's handler requests the stop
// THEN run() returns within 100 ms.
TEST(StopRelay, SignalEndsAnIdleLockstepWaitAtOnce) { EXPECT_LT(msFromSignalToEnd(RunMode::kLockstep), 100.0); }

// The same for a realtime input-driven executor whose watchdog is 30 s away.
TEST(StopRelay, SignalEndsAnIdleRealtimeWaitAtOnce) { EXPECT_LT(msFromSignalToEnd(RunMode::kRealtime), 100.0); }

// A Wakeup that subscribes after the request is interrupted at once (a node whose context is
// made while the stop is under way does not wait for its first deadline).
TEST(StopRelay, LateSubscriberIsInterruptedAtOnce) {
  fcs::runtime::startStopRelay();
  {
    Wakeup first;
    StopSubscription wakes(first);
    fcs::runtime::relayStopRequest();
    EXPECT_FALSE(first.waitUntil(std::chrono::steady_clock::now() + std::chrono::seconds(20)));
  }
  Wakeup late;
  StopSubscription wakes(late);
  const std::int64_t before = monotonicNs();
  EXPECT_FALSE(late.waitUntil(std::chrono::steady_clock::now() + std::chrono::seconds(20)));
  EXPECT_LT(static_cast<double>(monotonicNs() - before) * 1e-6, 100.0);
}

// An interrupted Wakeup still reports a pending input as input.
TEST(StopRelay, InterruptKeepsAPendingNotify) {
  Wakeup w;
  w.notify();
  w.interrupt();
  std::int64_t at = -1;
  EXPECT_TRUE(w.waitUntil(std::chrono::steady_clock::now() + std::chrono::seconds(20), &at));
  EXPECT_GT(at, 0);
  EXPECT_FALSE(w.waitUntil(std::chrono::steady_clock::now() + std::chrono::seconds(20)));
}

// steady_clock is CLOCK_MONOTONIC: Wakeup::waitUntilNs takes monotonicNs() deadlines.
TEST(StopRelay, SteadyClockIsClockMonotonic) {
  const std::int64_t a = monotonicNs();
  const std::int64_t s = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::steady_clock::now().time_since_epoch()).count();
  const std::int64_t b = monotonicNs();
  EXPECT_LE(a, s);
  EXPECT_LE(s, b);
}

}  // namespace
