#pragma once
// A few rare messages (operator commands) from DDS listeners to the executor:
// a fixed ring under a mutex that only the listeners wait for; the executor
// takes the lock with try_lock and, if a listener holds it, looks again next
// step. No allocation.
#include <array>
#include <cstddef>
#include <mutex>

namespace fcs::runtime {

template <class T, std::size_t N>
class Mailbox {
 public:
  /// Listener side; false when full (the message is not taken).
  bool post(const T& value) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (size_ == N) return false;
    ring_[(head_ + size_) % N] = value;
    ++size_;
    return true;
  }
  /// Executor side: hands every waiting message to f, oldest first; never waits.
  template <class F>
  void drain(F f) {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;
    for (; size_ > 0; --size_, head_ = (head_ + 1) % N) f(ring_[head_]);
  }

 private:
  std::mutex mutex_;
  std::array<T, N> ring_{};
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace fcs::runtime
