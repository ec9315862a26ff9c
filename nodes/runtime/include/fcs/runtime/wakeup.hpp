#pragma once
// Wakes a node's executor when a driving input arrives. Listeners call
// notify(); the executor waits with an absolute deadline, and learns when the
// first notification of the batch came (its input wake-up latency). A stop
// request interrupts the wait at once (stop_relay.hpp), whatever the deadline.
// In lockstep the executor may take the notifications itself (setDirect): then
// notify() runs the executor's step on the notifying thread, and no thread is woken.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "fcs/runtime/clock.hpp"

namespace fcs::runtime {

class Wakeup {
 public:
  using Direct = void (*)(void*);

  void notify() {
    in_flight_.fetch_add(1);
    if (const Direct f = direct_.load()) {
      f(direct_arg_.load());
      in_flight_.fetch_sub(1);
      return;
    }
    in_flight_.fetch_sub(1);
    wakeWaiter();
  }
  /// Wakes the waiter, whether or not a direct handler is set (the handler's own thread uses it).
  void wakeWaiter() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_++ == 0) first_ns_ = monotonicNs();
    }
    cv_.notify_one();
  }
  /// From now on notify() calls f(arg) on the notifying thread instead of waking the waiter;
  /// setDirect(nullptr, nullptr) returns once no call of the old handler is in flight.
  /// The argument is set before the handler and cleared after the last call in flight, so a
  /// notify() that saw the handler also sees its argument.
  void setDirect(Direct f, void* arg) {
    if (f) {
      direct_arg_.store(arg);
      direct_.store(f);
      return;
    }
    direct_.store(nullptr);
    while (in_flight_.load() != 0) std::this_thread::yield();
    direct_arg_.store(nullptr);
  }
  /// Ends the current wait and every later one at once (the process is stopping).
  void interrupt() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      interrupted_ = true;
    }
    cv_.notify_all();
  }
  /// Waits until notified, interrupted or the deadline passes; returns true when notified,
  /// with the CLOCK_MONOTONIC time of the first notification in *notified_ns.
  bool waitUntil(std::chrono::steady_clock::time_point deadline, std::int64_t* notified_ns = nullptr) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_until(lock, deadline, [&] { return pending_ > 0 || interrupted_; });
    const bool woken = pending_ > 0;
    if (woken && notified_ns) *notified_ns = first_ns_;
    pending_ = 0;
    return woken;
  }
  /// The same with a CLOCK_MONOTONIC deadline in ns (std::chrono::steady_clock is CLOCK_MONOTONIC here).
  bool waitUntilNs(std::int64_t deadline_ns, std::int64_t* notified_ns = nullptr) {
    return waitUntil(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(deadline_ns)), notified_ns);
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t pending_ = 0;
  std::int64_t first_ns_ = 0;
  bool interrupted_ = false;
  std::atomic<Direct> direct_{nullptr};
  std::atomic<void*> direct_arg_{nullptr};
  std::atomic<int> in_flight_{0};  ///< notify() calls inside the direct handler, or about to be
};

}  // namespace fcs::runtime
