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

#include "fcs/runtime/wakeup.hpp"

namespace fcs::runtime {

enum class RunMode { kLockstep, kRealtime };
enum class Drive { kTimer, kInput };

struct ExecutorConfig {
  RunMode mode = RunMode::kLockstep;
  Drive drive = Drive::kInput;
  double period_s = 0.005;
  double lockstep_wait_s = 0.5;  ///< poll(kDeadline) after this long without input in lockstep
};

enum class Event { kInput, kDeadline };

struct ExecutorStats {
  std::atomic<std::uint64_t> wakeups{0}, overruns{0}, deadlines{0};
  std::atomic<std::int64_t> last_lateness_ns{0};
};

/// Requests SCHED_FIFO and mlockall when permitted; returns a one-line report.
const char* tryRealtimeScheduling(int fifo_priority);

class Executor {
 public:
  Executor(const ExecutorConfig& config, Wakeup& wakeup, const std::atomic<bool>& stop);

  /// Runs until poll returns false or stop is set.
  void run(const std::function<bool(Event)>& poll);
  const ExecutorStats& stats() const { return stats_; }

 private:
  void runTimer(const std::function<bool(Event)>& poll);
  void runInput(const std::function<bool(Event)>& poll);

  ExecutorConfig config_;
  Wakeup& wakeup_;
  const std::atomic<bool>& stop_;
  ExecutorStats stats_;
};

}  // namespace fcs::runtime
