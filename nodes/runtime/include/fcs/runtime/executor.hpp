#pragma once
// The 200 Hz node executor.
//  - realtime, timer-driven (plant, reference): absolute deadlines with
//    clock_nanosleep(TIMER_ABSTIME): next += period; overruns counted and
//    skipped ahead.
//  - realtime, input-driven (noise, EKF, controller): steps on the arrival of
//    the driving input; the period is the watchdog deadline.
//  - lockstep: steps on input only; the deadline is a bounded wait that is reported.
#include <atomic>
#include <cstdint>
#include <functional>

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
  /// Loop iterations before heap allocations inside poll() are counted.
  std::uint64_t warmup_iterations = 200;
};

enum class Event { kInput, kDeadline };

struct ExecutorStats {
  std::atomic<std::uint64_t> wakeups{0}, overruns{0}, deadlines{0};
  /// Heap allocations inside poll() after warm-up (operator new on the executor thread).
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

/// Requests SCHED_FIFO and mlockall when permitted; returns a one-line report.
const char* tryRealtimeScheduling(int fifo_priority);

class Executor {
 public:
  Executor(const ExecutorConfig& config, Wakeup& wakeup, const std::atomic<bool>& stop);

  /// Runs until poll returns false or stop is set.
  void run(const std::function<bool(Event)>& poll);
  ExecutorStats& stats() { return stats_; }
  /// Realtime wake-up lateness (the first 10 min at 200 Hz): timer mode, wake time minus
  /// the deadline; input mode, wake time minus the arrival (notify) of the input.
  const LatencyLog& lateness() const { return lateness_; }

 private:
  void runTimer(const std::function<bool(Event)>& poll);
  void runInput(const std::function<bool(Event)>& poll);
  /// poll(e), counting its heap allocations once warmed up.
  bool counted(const std::function<bool(Event)>& poll, Event e);

  ExecutorConfig config_;
  Wakeup& wakeup_;
  const std::atomic<bool>& stop_;
  ExecutorStats stats_;
  LatencyLog lateness_{200 * 600};
};

}  // namespace fcs::runtime
