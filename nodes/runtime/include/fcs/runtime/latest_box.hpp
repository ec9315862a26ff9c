#pragma once
// Latest-value box between a DDS listener (one writer thread) and a node's
// executor (one reader thread): a wait-free triple buffer. The writer never
// waits for the reader and the reader never waits for DDS; each read returns
// the newest complete sample with its receive time.
#include <array>
#include <atomic>
#include <cstdint>

namespace fcs::runtime {

template <class T>
struct Stamped {
  T value{};
  std::int64_t receive_ns = 0;  ///< CLOCK_MONOTONIC when the listener stored it
  std::uint64_t count = 0;      ///< samples stored so far (0: nothing yet)
};

template <class T>
class LatestBox {
 public:
  /// Writer side (listener thread).
  void write(const T& value, std::int64_t receive_ns) {
    Stamped<T>& slot = slots_[back_];
    slot.value = value;
    slot.receive_ns = receive_ns;
    slot.count = ++written_;
    back_ = static_cast<std::uint8_t>(middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh),
                                                       std::memory_order_acq_rel) & kIndex);
  }

  /// Reader side (executor thread): the newest sample (count 0 if none yet).
  const Stamped<T>& read() {
    if (middle_.load(std::memory_order_acquire) & kFresh)
      front_ = static_cast<std::uint8_t>(middle_.exchange(front_, std::memory_order_acq_rel) & kIndex);
    return slots_[front_];
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  std::array<Stamped<T>, 3> slots_{};
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t back_ = 0, front_ = 2;
  std::uint64_t written_ = 0;  // writer thread only
};

}  // namespace fcs::runtime
