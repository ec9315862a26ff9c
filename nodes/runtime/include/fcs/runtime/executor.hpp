#pragma once
// The 200 Hz node executor.
//  - realtime, timer-driven (plant, reference): absolute deadlines with
//    clock_nanosleep(TIMER_ABSTIME): next += period; overruns counted and
//    skipped ahead.
//  - realtime, input-driven (noise, EKF, controller): steps on the arrival of
//    the driving input; a watchdog event (Event::kDeadline) comes 1.5 periods
//    after the last input, then once a period while none comes. Its deadline is
//    set from the last wake-up only, never advanced by an input, so it cannot
//    drift however many inputs come per period (issue 11: it did, by a period
//    per extra input, and the controller fell silent for seconds).
//  - lockstep: steps on input only; the deadline is a bounded wait that is reported.
//    With step_on_listener the step runs on the thread that notifies the Wakeup (the
//    DDS listener that stored the input), not on the executor thread: a hop then costs
//    one thread wake-up (the transport's), not two (issue 16). One thread steps at a
//    time; an input that comes while another thread steps is stepped by that thread
//    before it lets go. The executor thread keeps the bounded wait and the stop.
// A stop request (the stop flag, with the Wakeup interrupted: stop_relay.hpp)
// ends an input-driven wait at once; a timer-driven one sleeps at most a period.
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>

#include "fcs/runtime/clock.hpp"
#include "fcs/runtime/latency_log.hpp"
#include "fcs/runtime/wakeup.hpp"

namespace fcs::runtime {

enum class RunMode { kLockstep, kRealtime };
enum class Drive { kTimer, kInput };

struct ExecutorConfig {
  RunMode mode = RunMode::kLockstep;
  Drive drive = Drive::kInput;
  double period_s = 0.005;
  double lockstep_wait_s = 0.5;  ///< poll(kDeadline) after this long without input in lockstep
  /// Realtime, input-driven: the first watchdog event comes this many periods after the last input.
  double watchdog_periods = 1.5;
  /// Lockstep with a Wakeup: poll(kInput) on the notifying thread (see above).
  bool step_on_listener = false;
  /// Loop iterations before heap allocations inside poll() are counted.
  std::uint64_t warmup_iterations = 200;
};

enum class Event { kInput, kDeadline };

struct ExecutorStats {
  std::atomic<std::uint64_t> wakeups{0}, overruns{0}, deadlines{0};
  /// Heap allocations inside poll() after warm-up (operator new on the thread that polls).
  std::atomic<std::uint64_t> loop_allocations{0};
  /// Of loop_allocations, those inside Fast DDS calls (DataWriter::write).
  std::atomic<std::uint64_t> loop_dds_allocations{0};
  /// Worst timer wake-up lateness since takeMaxLateness() was last called.
  std::atomic<std::int64_t> max_lateness_ns{0};

  void recordLateness(std::int64_t ns) {
    std::int64_t seen = max_lateness_ns.load(std::memory_order_relaxed);
    while (ns > seen && !max_lateness_ns.compare_exchange_weak(seen, ns, std::memory_order_relaxed)) {
    }
  }
  std::int64_t takeMaxLateness() { return max_lateness_ns.exchange(0, std::memory_order_relaxed); }
};

/// Where an input-driven executor waits and reads the time: the node's Wakeup on
/// CLOCK_MONOTONIC, or a simulated clock in tests (tests/runtime/test_executor.cpp).
class InputWait {
 public:
  virtual ~InputWait() = default;
  virtual std::int64_t nowNs() = 0;
  /// Until an input is notified (true, with the batch's first notification time),
  /// the deadline passes, or the wait is interrupted (false).
  virtual bool waitUntilNs(std::int64_t deadline_ns, std::int64_t* notified_ns) = 0;
};

/// Requests SCHED_FIFO and mlockall when permitted; returns a one-line report.
const char* tryRealtimeScheduling(int fifo_priority);

class Executor {
 public:
  Executor(const ExecutorConfig& config, Wakeup& wakeup, const std::atomic<bool>& stop);
  /// Input-driven runs wait on `wait` (a simulated clock in tests).
  Executor(const ExecutorConfig& config, InputWait& wait, const std::atomic<bool>& stop);

  /// Runs until poll returns false or stop is set.
  void run(const std::function<bool(Event)>& poll);
  ExecutorStats& stats() { return stats_; }
  /// Realtime wake-up lateness (the first 10 min at 200 Hz): timer mode, wake time minus
  /// the deadline; input mode, wake time minus the arrival (notify) of the input.
  const LatencyLog& lateness() const { return lateness_; }

 private:
  void runTimer(const std::function<bool(Event)>& poll);
  void runInput(const std::function<bool(Event)>& poll);
  void runOnListener(const std::function<bool(Event)>& poll);
  /// A notification while runOnListener runs (Wakeup::setDirect): steps on this thread
  /// unless another thread steps, which then steps this input too.
  void offer();
  static void offerOn(void* executor) { static_cast<Executor*>(executor)->offer(); }
  /// Steps while inputs are pending, unless another thread steps (which then steps them).
  void stepPending();
  /// One poll by the thread that holds busy_; a false return or an exception ends the run.
  void stepOnce(Event e);
  /// poll(e), counting its heap allocations once warmed up.
  bool counted(const std::function<bool(Event)>& poll, Event e);

  /// The real InputWait: the node's Wakeup on CLOCK_MONOTONIC.
  struct WakeupWait final : InputWait {
    explicit WakeupWait(Wakeup* w) : wakeup(w) {}
    std::int64_t nowNs() override { return monotonicNs(); }
    bool waitUntilNs(std::int64_t deadline_ns, std::int64_t* notified_ns) override {
      return wakeup->waitUntilNs(deadline_ns, notified_ns);
    }
    Wakeup* wakeup;
  };

  ExecutorConfig config_;
  WakeupWait wakeup_wait_;
  // runOnListener's state, shared by the notifying threads and the executor thread.
  const std::function<bool(Event)>* poll_ = nullptr;
  std::atomic<bool> busy_{false};     ///< a thread is stepping
  std::atomic<bool> pending_{false};  ///< an input came that no step has seen yet
  std::atomic<bool> done_{false};     ///< poll returned false or threw
  std::atomic<std::int64_t> last_step_ns_{0};
  std::exception_ptr error_;          ///< what a step threw, rethrown by run()
  InputWait& wait_;
  const std::atomic<bool>& stop_;
  ExecutorStats stats_;
  LatencyLog lateness_{200 * 600};
};

}  // namespace fcs::runtime
