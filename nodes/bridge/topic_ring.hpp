#pragma once
// The hand-off of one topic's samples from its DDS listener thread to the bridge's I/O
// thread: a ring of `capacity` preallocated payload buffers under a mutex held only for a
// copy. When the I/O thread falls that far behind, the oldest samples are overwritten
// (counted): the listener never waits, so the bridge never slows a writer.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

namespace fcs::bridge {

struct Sample {
  std::vector<std::uint8_t> bytes;  ///< the DDS payload as received (CDR encapsulation included)
  std::uint64_t stamp_ns = 0;       ///< header.stamp_ns (CLOCK_REALTIME at publication)
  std::int64_t arrival_ns = 0;      ///< CLOCK_MONOTONIC when the listener got it
};

class TopicRing {
 public:
  TopicRing(std::size_t capacity, std::size_t reserve_bytes) : slots_(capacity < 1 ? 1 : capacity) {
    for (Sample& s : slots_) s.bytes.reserve(reserve_bytes);
  }

  /// Listener thread: copies the payload (no allocation once a slot has grown to it).
  void push(const std::uint8_t* data, std::size_t size, std::uint64_t stamp_ns, std::int64_t arrival_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (count_ == slots_.size()) {  // full: the oldest goes
      first_ = (first_ + 1) % slots_.size();
      --count_;
      overwritten_.fetch_add(1, std::memory_order_relaxed);
    }
    Sample& s = slots_[(first_ + count_) % slots_.size()];
    s.bytes.assign(data, data + size);
    s.stamp_ns = stamp_ns;
    s.arrival_ns = arrival_ns;
    ++count_;
  }

  /// I/O thread: moves every waiting sample, oldest first, into out[0..n) (buffers are
  /// swapped, not copied: out keeps its capacity for the next call) and returns n.
  std::size_t take(std::vector<Sample>& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (out.size() < count_) out.resize(count_);
    const std::size_t n = count_;
    for (std::size_t i = 0; i < n; ++i) {
      Sample& s = slots_[(first_ + i) % slots_.size()];
      std::swap(out[i].bytes, s.bytes);
      out[i].stamp_ns = s.stamp_ns;
      out[i].arrival_ns = s.arrival_ns;
    }
    first_ = (first_ + n) % slots_.size();
    count_ = 0;
    return n;
  }

  /// Samples overwritten before the I/O thread took them.
  std::uint64_t overwritten() const { return overwritten_.load(std::memory_order_relaxed); }

 private:
  std::mutex mutex_;
  std::vector<Sample> slots_;
  std::size_t first_ = 0, count_ = 0;
  std::atomic<std::uint64_t> overwritten_{0};
};

}  // namespace fcs::bridge
