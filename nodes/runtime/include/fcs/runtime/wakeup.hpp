#pragma once
// Wakes a node's executor when a driving input arrives. Listeners call
// notify(); the executor waits with an absolute deadline.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace fcs::runtime {

class Wakeup {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++pending_;
    }
    cv_.notify_one();
  }
  /// Waits until notified or the deadline passes; returns true when notified.
  bool waitUntil(std::chrono::steady_clock::time_point deadline) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool woken = cv_.wait_until(lock, deadline, [&] { return pending_ > 0; });
    pending_ = 0;
    return woken;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t pending_ = 0;
};

}  // namespace fcs::runtime
