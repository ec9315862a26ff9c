#pragma once
// Wakes a node's executor when a driving input arrives. Listeners call
// notify(); the executor waits with an absolute deadline, and learns when the
// first notification of the batch came (its input wake-up latency).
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
  /// Waits until notified or the deadline passes; returns true when notified,
  /// with the CLOCK_MONOTONIC time of the first notification in *notified_ns.
  bool waitUntil(std::chrono::steady_clock::time_point deadline, std::int64_t* notified_ns = nullptr) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool woken = cv_.wait_until(lock, deadline, [&] { return pending_ > 0; });
    if (woken && notified_ns) *notified_ns = first_ns_;
    pending_ = 0;
    return woken;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t pending_ = 0;
  std::int64_t first_ns_ = 0;
};

}  // namespace fcs::runtime
