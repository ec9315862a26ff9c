#include "pump.hpp"

#include <boost/asio/post.hpp>

#include "fcs/runtime/clock.hpp"
#include "fcs/runtime/topics.hpp"

namespace fcs::bridge {

namespace {
constexpr std::size_t kRingSamples = 256;           // > 1 s of a 200 Hz topic behind the I/O thread
constexpr std::size_t kReserveBytes = 512;          // (every fcs payload is smaller)
constexpr auto kTick = std::chrono::milliseconds(50);  // time at 20 Hz
constexpr int kTicksPerReport = 20;                 // drops once a second
}  // namespace

Pump::Pump(boost::asio::io_context& io, Hub& hub, const std::vector<double>& max_hz) : io_(io), hub_(hub), timer_(io) {
  for (std::size_t i = 0; i < hub.channels().size(); ++i) {
    rings_.push_back(std::make_unique<TopicRing>(kRingSamples, kReserveBytes));
    limits_.emplace_back(i < max_hz.size() ? max_hz[i] : 0.0);
  }
}

void Pump::wake() {
  if (!pending_.exchange(true, std::memory_order_acq_rel))
    boost::asio::post(io_, [this] {
      pending_.store(false, std::memory_order_release);  // (first: a sample during the drain posts again)
      drain();
    });
}

void Pump::start() {
  timer_.expires_after(kTick);
  timer_.async_wait([this](boost::system::error_code ec) {
    if (ec) return;
    tick();
    start();
  });
}

void Pump::stop() { timer_.cancel(); }

std::uint64_t Pump::overwritten() const {
  std::uint64_t n = 0;
  for (const auto& r : rings_) n += r->overwritten();
  return n;
}

void Pump::drain() {
  const auto& channels = hub_.channels();
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const Channel& c = channels[i];
    const std::size_t n = rings_[i]->take(taken_);
    for (std::size_t k = 0; k < n; ++k) {
      Sample& s = taken_[k];
      if (c.topic == runtime::kTopicHealth) {
        std::string node;
        int state = 0;
        if (decodeHealth(s.bytes.data(), s.bytes.size(), node, state)) events(watch_.health(node, state, s.arrival_ns));
      } else if (c.topic == runtime::kTopicControllerStatus) {
        int mode = 0;
        if (decodeControllerMode(s.bytes.data(), s.bytes.size(), mode))
          if (const auto e = watch_.mode(mode)) events({*e});
      } else if (c.topic == runtime::kTopicTruth) {
        time_ns_ = s.stamp_ns;
      }
      if (!limits_[i].pass(static_cast<std::int64_t>(s.stamp_ns))) continue;
      hub_.dispatch(Outgoing(c, s));
    }
  }
}

void Pump::tick() {
  if (time_ns_ != time_sent_ns_) {
    hub_.broadcast(timeFrame(time_ns_));
    time_sent_ns_ = time_ns_;
  }
  events(watch_.check(runtime::monotonicNs()));
  if (++ticks_ % kTicksPerReport == 0) hub_.reportDrops();
}

void Pump::events(const std::vector<Event>& list) {
  for (const Event& e : list) {
    hub_.log().log(e.level == StatusLevel::kError ? spdlog::level::warn : spdlog::level::info, "{}", e.message);
    hub_.status(e.level, e.message, e.id);
  }
}

}  // namespace fcs::bridge
