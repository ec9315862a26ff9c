#include "fcs/runtime/executor.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>


#include "fcs/runtime/alloc_count.hpp"
#include "fcs/runtime/clock.hpp"

namespace fcs::runtime {
namespace {

constexpr std::int64_t kNsPerS = 1000000000LL;

timespec toTimespec(std::int64_t ns) { return {static_cast<time_t>(ns / kNsPerS), static_cast<long>(ns % kNsPerS)}; }

}  // namespace

const char* tryRealtimeScheduling(int fifo_priority) {
  sched_param p{};
  p.sched_priority = fifo_priority;
  const bool fifo = sched_setscheduler(0, SCHED_FIFO, &p) == 0;
  // MCL_ONFAULT: lock pages as they are touched. Without it every thread's whole
  // 8 MB stack (Fast DDS starts many threads) is faulted in: ~100 MB RSS per node.
  const bool locked = mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) == 0;
  if (fifo && locked) return "SCHED_FIFO and mlockall in effect";
  if (fifo) return "SCHED_FIFO in effect; mlockall not permitted (pages may fault in)";
  if (locked) return "mlockall in effect; SCHED_FIFO not permitted (running SCHED_OTHER, expect ms-scale jitter)";
  return "SCHED_FIFO and mlockall not permitted (need root or CAP_SYS_NICE/CAP_IPC_LOCK): running SCHED_OTHER";
}

Executor::Executor(const ExecutorConfig& config, Wakeup& wakeup, const std::atomic<bool>& stop)
    : config_(config), wakeup_wait_(&wakeup), wait_(wakeup_wait_), stop_(stop) {}

Executor::Executor(const ExecutorConfig& config, InputWait& wait, const std::atomic<bool>& stop)
    : config_(config), wakeup_wait_(nullptr), wait_(wait), stop_(stop) {}

bool Executor::counted(const std::function<bool(Event)>& poll, Event e) {
  if (stats_.wakeups.load(std::memory_order_relaxed) <= config_.warmup_iterations) return poll(e);
  const std::uint64_t before = threadAllocations(), dds_before = threadDdsAllocations();
  const bool go_on = poll(e);
  stats_.loop_allocations.fetch_add(threadAllocations() - before, std::memory_order_relaxed);
  stats_.loop_dds_allocations.fetch_add(threadDdsAllocations() - dds_before, std::memory_order_relaxed);
  return go_on;
}

void Executor::run(const std::function<bool(Event)>& poll) {
  if (config_.mode == RunMode::kRealtime && config_.drive == Drive::kTimer) runTimer(poll);
  else runInput(poll);
}

void Executor::runTimer(const std::function<bool(Event)>& poll) {
  const auto period = static_cast<std::int64_t>(config_.period_s * 1e9);
  std::int64_t next = monotonicNs() + period;
  while (!stop_.load(std::memory_order_relaxed)) {
    const timespec deadline = toTimespec(next);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) != 0) {
      if (stop_.load(std::memory_order_relaxed)) return;
    }
    const std::int64_t now = monotonicNs();
    stats_.recordLateness(now - next);
    lateness_.record(now - next);
    stats_.wakeups.fetch_add(1, std::memory_order_relaxed);
    if (!counted(poll, Event::kDeadline)) return;
    next += period;
    const std::int64_t after = monotonicNs();
    if (after > next) {  // overran one or more periods: count them and skip ahead
      const std::int64_t missed = (after - next) / period + 1;
      stats_.overruns.fetch_add(static_cast<std::uint64_t>(missed), std::memory_order_relaxed);
      next += missed * period;
    }
  }
}

void Executor::runInput(const std::function<bool(Event)>& poll) {
  const bool realtime = config_.mode == RunMode::kRealtime;
  if (!realtime && config_.step_on_listener && wakeup_wait_.wakeup) return runOnListener(poll);
  const auto period = static_cast<std::int64_t>(config_.period_s * 1e9);
  // Realtime: the watchdog fires watchdog_periods after the last input (the first
  // overdue one), then once a period. Lockstep: a bounded wait after every wake-up.
  const auto after_input = static_cast<std::int64_t>(
      (realtime ? config_.period_s * config_.watchdog_periods : config_.lockstep_wait_s) * 1e9);
  std::int64_t deadline = wait_.nowNs() + after_input;
  while (!stop_.load(std::memory_order_relaxed)) {
    std::int64_t notified_ns = 0;
    const bool input = wait_.waitUntilNs(deadline, &notified_ns);
    if (stop_.load(std::memory_order_relaxed)) return;  // a stop request interrupts the wait
    const std::int64_t woke = wait_.nowNs();
    if (input && realtime) lateness_.record(woke - notified_ns);
    stats_.wakeups.fetch_add(1, std::memory_order_relaxed);
    if (!input) stats_.deadlines.fetch_add(1, std::memory_order_relaxed);
    if (!counted(poll, input ? Event::kInput : Event::kDeadline)) return;
    // From the wake-up, never from the old deadline: an input can only pull the watchdog
    // back to 1.5 periods from now, so it is never further ahead than that.
    if (input || !realtime) {
      deadline = woke + after_input;
      continue;
    }
    deadline += period;  // silent: once a period on the grid of the first watchdog event
    const std::int64_t now = wait_.nowNs();
    if (now >= deadline) {  // the poll overran one or more periods: count them and skip ahead
      const std::int64_t missed = (now - deadline) / period + 1;
      stats_.overruns.fetch_add(static_cast<std::uint64_t>(missed), std::memory_order_relaxed);
      deadline += missed * period;
    }
  }
}

void Executor::runOnListener(const std::function<bool(Event)>& poll) {
  Wakeup& wakeup = *wakeup_wait_.wakeup;
  const auto after_input = static_cast<std::int64_t>(config_.lockstep_wait_s * 1e9);
  poll_ = &poll;
  last_step_ns_.store(monotonicNs());
  wakeup.setDirect(&Executor::offerOn, this);
  {
    // However the loop ends (a step's exception included), no step runs once this is left.
    struct Unhook {
      Wakeup& w;
      ~Unhook() { w.setDirect(nullptr, nullptr); }
    } unhook{wakeup};
    offer();  // inputs notified before the hook: the poll reads the boxes, so one step sees them
    while (!stop_.load(std::memory_order_relaxed) && !done_.load()) {
      // Woken by the end of the run (a step's wakeWaiter), a stop request or the bounded wait.
      const std::int64_t due = last_step_ns_.load() + after_input;
      if (monotonicNs() < due) {
        wakeup.waitUntilNs(due, nullptr);
        continue;  // (inputs stepped meanwhile move the bound)
      }
      bool idle = false;
      if (!busy_.compare_exchange_strong(idle, true)) {
        // A thread steps across the bound: not a silence. Look again a bound later (not at
        // once: spinning would take the CPU from the stepping thread).
        wakeup.waitUntilNs(monotonicNs() + after_input, nullptr);
        continue;
      }
      // A step that ended between the look at the clock and the CAS is no silence either.
      if (monotonicNs() >= last_step_ns_.load() + after_input) stepOnce(Event::kDeadline);
      busy_.store(false);
      stepPending();  // an input that came while this thread held busy_
    }
  }
  if (error_) std::rethrow_exception(error_);
}

void Executor::offer() {
  pending_.store(true);
  stepPending();
}

void Executor::stepPending() {
  while (pending_.load()) {
    bool idle = false;
    if (!busy_.compare_exchange_strong(idle, true)) return;  // the stepping thread sees pending_
    while (pending_.exchange(false)) stepOnce(Event::kInput);
    busy_.store(false);  // then pending_ is looked at again: an input may have come just before
  }
}

void Executor::stepOnce(Event e) {
  if (done_.load() || stop_.load(std::memory_order_relaxed)) return;
  stats_.wakeups.fetch_add(1, std::memory_order_relaxed);
  if (e == Event::kDeadline) stats_.deadlines.fetch_add(1, std::memory_order_relaxed);
  bool go_on = false;
  try {
    go_on = counted(*poll_, e);
  } catch (...) {
    error_ = std::current_exception();
  }
  last_step_ns_.store(monotonicNs());
  if (go_on) return;
  done_.store(true);
  wakeup_wait_.wakeup->wakeWaiter();
}

}  // namespace fcs::runtime
