// The executor stopped from another thread (the signal handler's stop flag):
// input-driven and timer-driven runs end cleanly, with at most one poll after
// the stop is set; the listener -> box -> executor hand-off stays consistent.
// The realtime watchdog in simulated time: it never drifts, however many inputs
// come per period. Lockstep on the listener thread (issue 16): one step at a time, none lost.
#include "fcs/runtime/executor.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <vector>

#include "fcs/runtime/clock.hpp"
#include "fcs/runtime/latest_box.hpp"

namespace {

using fcs::runtime::Drive;
using fcs::runtime::Event;
using fcs::runtime::Executor;
using fcs::runtime::ExecutorConfig;
using fcs::runtime::InputWait;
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

/// Simulated time for the input-driven executor: inputs come at scripted times, and a
/// wait jumps to the next input or to the deadline. Inputs that came while the poll ran
/// are one batch, reported at once (as the Wakeup coalesces notifications).
class SimulatedInputs final : public InputWait {
 public:
  explicit SimulatedInputs(std::vector<std::int64_t> inputs_ns) : inputs_(std::move(inputs_ns)) {}
  std::int64_t nowNs() override { return now_; }
  bool waitUntilNs(std::int64_t deadline_ns, std::int64_t* notified_ns) override {
    if (next_ < inputs_.size() && inputs_[next_] <= std::max(now_, deadline_ns)) {
      *notified_ns = inputs_[next_];
      now_ = std::max(now_, inputs_[next_]);
      while (next_ < inputs_.size() && inputs_[next_] <= now_) ++next_;
      return true;
    }
    now_ = std::max(now_, deadline_ns);
    return false;
  }
  void advance(std::int64_t ns) { now_ += ns; }
  std::int64_t lastInputNs() const { return inputs_.back(); }

 private:
  std::vector<std::int64_t> inputs_;
  std::size_t next_ = 0;
  std::int64_t now_ = 0;
};

// GIVEN a realtime input-driven executor (the controller's: its measurement, estimate and
// reference each wake it) and 1, 2 or 3 inputs per period for 60 s, with a 4-period silence
// every 2 s and a last silence at the end
// WHEN it runs (each poll costs 50 us of simulated time)
// THEN no watchdog event comes while the inputs flow, and after every last input the first
// one comes exactly 1.5 periods later, then one per period: the deadline never drifts
// (issue 11: it moved a period ahead per extra input, and the controller fell silent).
TEST(Executor, RealtimeWatchdogNeverDriftsWhateverTheInputsPerPeriod) {
  constexpr std::int64_t kPeriod = 5'000'000, kPollCost = 50'000;
  constexpr std::int64_t kFlightPeriods = 60 * 200, kBurstPeriods = 400, kSilencePeriods = 4;
  for (int per_period : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(per_period) + " inputs per period");
    std::vector<std::int64_t> inputs;
    std::vector<std::int64_t> last_before_silence;
    for (std::int64_t k = 0; k < kFlightPeriods; ++k) {
      if (k % kBurstPeriods >= kBurstPeriods - kSilencePeriods) continue;  // silent
      for (int j = 0; j < per_period; ++j) inputs.push_back(kPeriod + k * kPeriod + j * kPeriod / (per_period + 1));
      if (k % kBurstPeriods == kBurstPeriods - kSilencePeriods - 1) last_before_silence.push_back(inputs.back());
    }
    SimulatedInputs sim(inputs);
    ExecutorConfig c;
    c.mode = RunMode::kRealtime;
    c.drive = Drive::kInput;
    c.period_s = 0.005;
    std::atomic<bool> stop{false};
    Executor executor(c, sim, stop);
    std::vector<std::int64_t> watchdog_ns;
    std::uint64_t input_polls = 0;
    executor.run([&](Event e) {
      if (e == Event::kInput) ++input_polls;
      else watchdog_ns.push_back(sim.nowNs());
      sim.advance(kPollCost);
      return sim.nowNs() < sim.lastInputNs() + 10 * kPeriod;
    });
    EXPECT_EQ(input_polls, inputs.size()) << "every input woke the executor";
    ASSERT_EQ(last_before_silence.size(), kFlightPeriods / kBurstPeriods);
    for (const std::int64_t last : last_before_silence) {
      // The watchdog events of this silence: after `last`, before the next input.
      std::vector<std::int64_t> events;
      for (const std::int64_t t : watchdog_ns)
        if (t > last && t < last + (kSilencePeriods + 1) * kPeriod) events.push_back(t);
      ASSERT_GE(events.size(), 2u) << "silence after " << last << " ns";
      EXPECT_EQ(events[0] - last, kPeriod + kPeriod / 2) << "first watchdog event after the input at " << last
                                                         << " ns (drift: the deadline ran ahead)";
      for (std::size_t i = 1; i < events.size(); ++i) EXPECT_EQ(events[i] - events[i - 1], kPeriod);
    }
    std::uint64_t during_flight = 0;  // watchdog events while inputs came at least once a period
    for (const std::int64_t t : watchdog_ns) {
      bool in_silence = false;
      for (const std::int64_t last : last_before_silence)
        if (t > last && t < last + (kSilencePeriods + 1) * kPeriod) in_silence = true;
      if (!in_silence && t < sim.lastInputNs()) ++during_flight;
    }
    EXPECT_EQ(during_flight, 0u) << "a watchdog event while the inputs flowed";
    EXPECT_EQ(executor.stats().overruns.load(), 0u);
  }
}

// GIVEN a realtime input-driven executor whose poll, on a watchdog event, takes 3.2 periods
// THEN the next watchdog events skip ahead on the period grid, counted as overruns.
TEST(Executor, RealtimeWatchdogOverrunSkipsAheadAndCounts) {
  constexpr std::int64_t kPeriod = 5'000'000;
  SimulatedInputs sim({kPeriod});
  ExecutorConfig c;
  c.mode = RunMode::kRealtime;
  c.period_s = 0.005;
  std::atomic<bool> stop{false};
  Executor executor(c, sim, stop);
  std::vector<std::int64_t> watchdog_ns;
  executor.run([&](Event e) {
    if (e == Event::kDeadline) {
      watchdog_ns.push_back(sim.nowNs());
      if (watchdog_ns.size() == 1) sim.advance(3 * kPeriod + kPeriod / 5);
    }
    return watchdog_ns.size() < 3;
  });
  ASSERT_EQ(watchdog_ns.size(), 3u);
  EXPECT_EQ(watchdog_ns[0], kPeriod + kPeriod * 3 / 2);
  EXPECT_EQ(watchdog_ns[1], watchdog_ns[0] + 4 * kPeriod);  // periods 1-3 after it were missed
  EXPECT_EQ(watchdog_ns[2], watchdog_ns[1] + kPeriod);
  EXPECT_EQ(executor.stats().overruns.load(), 3u);
}

ExecutorConfig onListener() {
  ExecutorConfig c = config(RunMode::kLockstep, Drive::kInput);
  c.step_on_listener = true;
  c.lockstep_wait_s = 10.0;  // no bounded-wait poll within a test, unless it waits for one
  return c;
}

// GIVEN a lockstep executor that steps on the listener (issue 16)
// WHEN a listener thread stores samples 1..N and notifies after each
// THEN each of samples 2..N is polled once, on that listener's thread (sample 1 is repeated
// until a poll ran there: until then the executor thread's first offer may hold the step), in
// order, and the poll's false return at N ends the run, without a bounded-wait poll.
TEST(ExecutorOnListener, StepsOnTheNotifyingThreadAndEndsWithThePoll) {
  constexpr std::uint64_t kSamples = 2000;
  std::atomic<bool> stop{false};
  Wakeup wakeup;
  LatestBox<Sample> box;
  Executor executor(onListener(), wakeup, stop);
  std::atomic<bool> go{false}, polled_on_listener{false};
  std::atomic<std::thread::id> listener_id{};
  std::thread listener([&] {
    listener_id.store(std::this_thread::get_id());
    while (!go.load()) std::this_thread::yield();
    box.write(Sample{}, fcs::runtime::monotonicNs());
    while (!polled_on_listener.load()) {
      wakeup.notify();
      std::this_thread::yield();
    }
    for (std::uint64_t i = 2; i <= kSamples; ++i) {
      box.write(Sample{}, fcs::runtime::monotonicNs());
      wakeup.notify();
    }
  });
  while (listener_id.load() == std::thread::id{}) std::this_thread::yield();
  std::uint64_t seen = 0, later_on_listener = 0, later_elsewhere = 0, out_of_order = 0;
  executor.run([&](Event) {
    go.store(true);  // (the first poll, on the executor thread, lets the listener start)
    const bool here = std::this_thread::get_id() == listener_id.load();
    const Stamped<Sample>& in = box.read();
    if (in.count < seen) out_of_order++;
    seen = in.count;
    if (seen >= 2) (here ? later_on_listener : later_elsewhere)++;
    if (here) polled_on_listener.store(true);
    return seen < kSamples;
  });
  listener.join();
  EXPECT_EQ(seen, kSamples);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(later_on_listener, kSamples - 1) << "each notify of samples 2..N stepped once, on the listener";
  EXPECT_EQ(later_elsewhere, 0u);
  EXPECT_EQ(executor.stats().deadlines.load(), 0u);
}

// GIVEN two listener threads (the controller's measurement and estimate) notifying at once
// THEN no two polls ever run at the same time, and an input that came while the other thread
// stepped is not lost: the run ends on input polls (no bounded wait) once both reached N.
TEST(ExecutorOnListener, TwoListenersNeverStepAtOnceAndLoseNoInput) {
  constexpr std::uint64_t kSamples = 5000;
  for (int round = 0; round < 5; ++round) {
    std::atomic<bool> stop{false};
    Wakeup wakeup;
    LatestBox<Sample> a, b;
    Executor executor(onListener(), wakeup, stop);
    std::atomic<int> inside{0}, overlaps{0};
    auto feed = [&](LatestBox<Sample>& box) {
      return std::thread([&] {
        for (std::uint64_t i = 1; i <= kSamples; ++i) {
          box.write(Sample{}, fcs::runtime::monotonicNs());
          wakeup.notify();
        }
      });
    };
    std::thread ta = feed(a), tb = feed(b);
    executor.run([&](Event) {
      if (inside.fetch_add(1) != 0) overlaps++;
      const bool done = a.read().count == kSamples && b.read().count == kSamples;
      inside.fetch_sub(1);
      return !done;
    });
    ta.join();
    tb.join();
    EXPECT_EQ(overlaps.load(), 0) << "round " << round;
    EXPECT_EQ(executor.stats().deadlines.load(), 0u) << "round " << round << ": the last input was lost";
  }
}

// GIVEN a listener that notifies without pause
// WHEN runs end (the poll returns false) again and again
// THEN no notify ever reaches a stepping handler without its executor: the unhook clears the
// handler before its argument (a notify that saw the handler calls it with a null executor).
TEST(ExecutorOnListener, ANotifyRacingTheEndOfTheRunNeverStepsAGoneExecutor) {
  Wakeup wakeup;
  std::atomic<bool> quit{false};
  std::thread listener([&] {
    while (!quit.load()) wakeup.notify();
  });
  for (int round = 0; round < 2000; ++round) {  // (the old order crashed in 1 of 5 runs of 300 rounds)
    std::atomic<bool> stop{false};
    Executor executor(onListener(), wakeup, stop);
    int polls = 0;
    executor.run([&](Event) { return ++polls < 20; });
    EXPECT_EQ(polls, 20) << "round " << round;
  }
  quit.store(true);
  listener.join();
}

// GIVEN a step on the listener that throws (a lockstep order error)
// THEN run() rethrows it on the executor thread, and later notifies step no more.
TEST(ExecutorOnListener, AStepsExceptionEndsTheRunAndIsRethrown) {
  std::atomic<bool> stop{false};
  Wakeup wakeup;
  Executor executor(onListener(), wakeup, stop);
  std::atomic<int> polls{0};
  std::atomic<bool> go{false};
  std::thread listener([&] {
    while (!go.load()) std::this_thread::yield();
    for (int i = 0; i < 100; ++i) wakeup.notify();
  });
  EXPECT_THROW(executor.run([&](Event) {
                 go.store(true);
                 if (++polls == 5) throw std::runtime_error("lockstep: step 7 came before step 5");
                 return true;
               }),
               std::runtime_error);
  listener.join();
  EXPECT_EQ(polls.load(), 5);
}

// GIVEN no input at all
// THEN the bounded wait polls on the executor thread (kDeadline), and a stop ends the run.
TEST(ExecutorOnListener, WithoutInputTheBoundedWaitPollsAndAStopEnds) {
  ExecutorConfig c = onListener();
  c.lockstep_wait_s = 0.01;
  std::atomic<bool> stop{false};
  Wakeup wakeup;
  Executor executor(c, wakeup, stop);
  PollCounter polls{stop};
  const std::thread::id self = std::this_thread::get_id();
  std::atomic<int> elsewhere{0};
  std::thread stopper = stopWhen(stop, [&] { return polls.deadlines.load() >= 3; });
  executor.run([&](Event e) {
    if (std::this_thread::get_id() != self) elsewhere++;
    return polls.poll(e);
  });
  stopper.join();
  EXPECT_GE(polls.deadlines.load(), 3u);
  EXPECT_LE(polls.inputs.load(), 1u);  // (the first offer)
  EXPECT_LE(polls.after_stop.load(), 1u);
  EXPECT_EQ(elsewhere.load(), 0);
}

}  // namespace
