#pragma once
// A Writer that publishes either at once, on the calling (executor) thread, or
// (--publish thread, realtime) through a publisher thread: write() copies the
// sample into a fixed ring and wakes the thread, which makes the Fast DDS call.
// The executor thread then makes no Fast DDS call and allocates nothing (Fast DDS
// 2.9 allocates inside DataWriter::write, docs/PERFORMANCE.md), at the price of
// one more thread wake-up per hop.
#include <pthread.h>
#include <sched.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <utility>

#include "fcs/runtime/dds.hpp"
#include "fcs/runtime/wakeup.hpp"

namespace fcs::runtime {

/// Sink: what makes the publishing call, the DDS Writer; the runtime tests pass
/// their own (bool write(Msg&), int matchedReaders() const) to test the thread without DDS.
template <class Msg, class PubSubType, class Sink = Writer<Msg, PubSubType>>
class QueuedWriter {
 public:
  QueuedWriter(Participant& p, const std::string& topic_name)
      : QueuedWriter(p.publishThread(), p.publisherFifoPriority(), p, topic_name) {}
  /// The sink is built from sink_args; threaded: a publisher thread makes its write calls.
  template <class... SinkArgs>
  QueuedWriter(bool threaded, int fifo_priority, SinkArgs&&... sink_args)
      : writer_(std::forward<SinkArgs>(sink_args)...), threaded_(threaded), fifo_priority_(fifo_priority) {
    if (threaded_) thread_ = std::thread([this] { drain(); });
  }
  ~QueuedWriter() {
    if (!threaded_) return;
    quit_.store(true);
    wakeup_.notify();
    thread_.join();
  }
  QueuedWriter(const QueuedWriter&) = delete;
  QueuedWriter& operator=(const QueuedWriter&) = delete;

  /// Publishes (inline) or queues (threaded) the sample; false if DDS refused it or the ring was full.
  bool write(Msg& msg) {
    if (!threaded_) return writer_.write(msg);
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == kSlots) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    ring_[head % kSlots] = msg;
    head_.store(head + 1, std::memory_order_release);
    wakeup_.notify();
    return true;
  }
  int matchedReaders() const { return writer_.matchedReaders(); }
  /// Samples not published because the ring was full (threaded only).
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint64_t kSlots = 64;  // 0.3 s at 200 Hz

  void drain() {
    if (fifo_priority_ > 0) {  // just below the executor, when permitted (else SCHED_OTHER)
      sched_param sp{};
      sp.sched_priority = fifo_priority_;
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    }
    for (;;) {
      wakeup_.waitUntil(std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
      const bool last = quit_.load();
      for (std::uint64_t tail = tail_.load(std::memory_order_relaxed); tail != head_.load(std::memory_order_acquire);
           ++tail) {
        out_ = ring_[tail % kSlots];
        tail_.store(tail + 1, std::memory_order_release);
        writer_.write(out_);
      }
      if (last) return;
    }
  }

  Sink writer_;
  const bool threaded_;
  const int fifo_priority_;
  std::array<Msg, kSlots> ring_{};
  Msg out_{};
  std::atomic<std::uint64_t> head_{0}, tail_{0}, dropped_{0};
  std::atomic<bool> quit_{false};
  Wakeup wakeup_;
  std::thread thread_;
};

}  // namespace fcs::runtime
