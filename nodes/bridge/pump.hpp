#pragma once
// The I/O thread's side of the samples: takes what the DDS listeners put into each
// channel's TopicRing (woken by wake(), which any thread may call and which never blocks:
// one post while a drain is pending), applies --max-rate-hz, watches fcs/health and
// fcs/controller/status for the status events, and hands every sample to the Hub. A 20 Hz
// timer sends the `time` message (the latest fcs/plant/truth header.stamp_ns), checks for
// lost nodes, and once a second has the hub report the clients that drop messages.
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <memory>
#include <vector>

#include "hub.hpp"
#include "node_watch.hpp"
#include "rate_limit.hpp"
#include "topic_ring.hpp"

namespace fcs::bridge {

class Pump {
 public:
  /// max_hz[i]: the limit of channels[i] (0: none).
  Pump(boost::asio::io_context& io, Hub& hub, const std::vector<double>& max_hz);
  std::vector<std::unique_ptr<TopicRing>>& rings() { return rings_; }
  /// Any thread: samples are waiting.
  void wake();
  void start();
  void stop();
  /// Samples the I/O thread did not take before their ring overwrote them.
  std::uint64_t overwritten() const;

 private:
  void drain();
  void tick();
  void events(const std::vector<Event>& list);

  boost::asio::io_context& io_;
  Hub& hub_;
  std::vector<std::unique_ptr<TopicRing>> rings_;
  std::vector<RateLimit> limits_;
  std::vector<Sample> taken_;
  std::atomic<bool> pending_{false};
  NodeWatch watch_;
  std::uint64_t time_ns_ = 0, time_sent_ns_ = 0;
  int ticks_ = 0;
  boost::asio::steady_timer timer_;
};

}  // namespace fcs::bridge
