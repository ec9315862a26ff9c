#include "seen.hpp"

#include <algorithm>

namespace fcs::top {

void Seen::sample(std::size_t topic, const WriterId& w, std::uint64_t seq, std::int64_t stamp_ns, std::uint32_t bytes,
                  std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  TopicSeen& t = topics_.at(topic);
  ++t.samples;
  t.bytes += bytes;
  t.last_arrival_ns = now_ns;
  auto [it, first] = t.writers.try_emplace(w);
  WriterSeen& s = it->second;
  if (first) {
    s.first_seq = seq;
    s.first_stamp_ns = stamp_ns;
  } else if (seq > s.seq + 1) {
    t.gaps += seq - s.seq - 1;
  } else if (seq <= s.seq) {
    return;  // a repeat or a late sample: neither a gap nor the latest
  }
  s.seq = seq;
  s.stamp_ns = stamp_ns;
  s.arrival_ns = now_ns;
}

void Seen::matched(std::size_t topic, const WriterId& w, bool matched) {
  std::lock_guard<std::mutex> lock(mutex_);
  TopicSeen& t = topics_.at(topic);
  t.publishers = std::max(0, t.publishers + (matched ? 1 : -1));
  if (!matched) t.writers.erase(w);  // its rate ends with it; its gaps stay counted
}

void Seen::health(const msg::NodeHealth& m, std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  NodeSeen& n = nodes_[m.node().to_string()];
  n.state = m.state();
  n.steps = m.steps();
  n.overruns = m.overruns();
  n.stale_inputs = m.stale_inputs();
  n.rejected_samples = m.rejected_samples();
  n.period_mean_s = m.period_mean_s();
  n.lateness_max_s = std::max(n.lateness_max_s, m.lateness_max_s());
  n.last_report_ns = now_ns;
}

void Seen::controllerMode(const std::string& node, msg::ControllerMode mode) {
  std::lock_guard<std::mutex> lock(mutex_);
  nodes_[node].mode = mode;
}

Snapshot Seen::take(std::int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  Snapshot s{now_ns, topics_, nodes_};
  for (auto& [name, n] : nodes_) n.lateness_max_s = 0.0;
  return s;
}

}  // namespace fcs::top
