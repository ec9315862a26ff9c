#include "hub.hpp"

#include "ws_session.hpp"

namespace fcs::bridge {

const std::shared_ptr<const std::string>& Outgoing::cdr() const {
  if (!cdr_) cdr_ = std::make_shared<const std::string>(sample_.bytes.begin(), sample_.bytes.end());
  return cdr_;
}

const std::shared_ptr<const std::string>& Outgoing::json() const {
  if (!json_tried_) {
    json_tried_ = true;
    std::string text = channel_.to_json(sample_.bytes.data(), sample_.bytes.size());
    if (!text.empty()) json_ = std::make_shared<const std::string>(std::move(text));
  }
  return json_;
}

Hub::Hub(const std::vector<Channel>& channels, HubConfig config, spdlog::logger& log, runtime::LatencyLog* send_latency)
    : channels_(channels), config_(std::move(config)), log_(log), send_latency_(send_latency) {}

void Hub::forEach(const std::function<void(WsSession&)>& f) {
  iterating_ = true;
  for (auto& [id, s] : sessions_) f(*s);
  iterating_ = false;
  for (const std::uint64_t id : leaving_) remove(id);
  leaving_.clear();
}

const Channel* Hub::channel(std::uint32_t id) const {
  for (const Channel& c : channels_)
    if (c.id == id) return &c;
  return nullptr;
}

void Hub::join(const std::shared_ptr<WsSession>& s) {
  sessions_[s->id()] = s;
  log_.info("client {} ({}) connected: {} channels", s->id(), s->peer(), s->encoding() == Encoding::kJson ? "json" : "cdr");
}

void Hub::leave(std::uint64_t id, const std::string& why) {
  const auto it = sessions_.find(id);
  if (it == sessions_.end()) return;
  log_.info("client {} ({}) left: {}; {} messages dropped for it", id, it->second->peer(), why,
            it->second->queue().droppedTotal());
  if (iterating_) return leaving_.push_back(id);
  remove(id);
}

void Hub::remove(std::uint64_t id) {
  const auto it = sessions_.find(id);
  if (it == sessions_.end()) return;
  std::uint64_t reported = 0;  // what the last report did not count yet goes to the total now
  for (const auto& [channel, n] : reported_[id]) reported += n;
  dropped.fetch_add(it->second->queue().droppedTotal() - reported, std::memory_order_relaxed);
  sessions_.erase(it);
  reported_.erase(id);
}

void Hub::dispatch(const Outgoing& sample) {
  forEach([&](WsSession& s) { s.offer(sample); });
}

void Hub::broadcast(const Frame& f) {
  forEach([&](WsSession& s) { s.send(f); });
}

void Hub::status(StatusLevel level, const std::string& message, const std::string& id) {
  Frame f;
  f.binary = false;
  f.droppable = false;
  f.body = std::make_shared<const std::string>(statusJson(level, message, id));
  broadcast(f);
}

void Hub::reportDrops() {
  // (collected first: a status can close a client whose control frames overflow)
  std::vector<std::pair<std::string, std::string>> reports;
  for (auto& [id, s] : sessions_) {
    auto& before = reported_[id];
    std::uint64_t total = 0;
    std::string detail;
    for (const auto& [channel, n] : s->queue().dropped()) {
      const std::uint64_t since = n - before[channel];
      if (since == 0) continue;
      total += since;
      const Channel* c = this->channel(channel);
      detail += (detail.empty() ? "" : ", ") + (c ? c->topic : std::string("time")) + " " + std::to_string(since);
      before[channel] = n;
    }
    if (total == 0) continue;
    dropped.fetch_add(total, std::memory_order_relaxed);
    reports.emplace_back("client " + std::to_string(id) + " (" + s->peer() + ") is too slow: " + std::to_string(total) +
                             " messages dropped in the last second (" + detail + "); " +
                             std::to_string(s->queue().droppedTotal()) + " since it connected",
                         "client-dropping:" + std::to_string(id));
  }
  for (const auto& [message, id] : reports) {
    log_.warn("{}", message);
    status(StatusLevel::kWarning, message, id);
  }
}

void Hub::closeAll() {
  const auto sessions = sessions_;  // (close() leaves the hub)
  for (auto& [id, s] : sessions) s->close("fcs_bridge is stopping");
}

}  // namespace fcs::bridge
