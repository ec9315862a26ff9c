#pragma once
// Wakes a node's executor when a driving input arrives. Listeners call
// notify(); the executor waits with an absolute deadline, and learns when the
// first notification of the batch came (its input wake-up latency). A stop
// request interrupts the wait at once (stop_relay.hpp), whatever the deadline.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

#include "fcs/runtime/clock.hpp"

namespace fcs::runtime {

class Wakeup {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_++ == 0) first_ns_ = monotonicNs();
    }
    cv_.notify_one();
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
};

}  // namespace fcs::runtime
