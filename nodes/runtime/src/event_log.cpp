#include "fcs/runtime/event_log.hpp"

#include <spdlog/fmt/fmt.h>

namespace fcs::runtime {

void EventLog::rejected(const char* topic, Rejection why, const char* field) {
  last_topic_.store(topic, std::memory_order_relaxed);
  last_why_.store(describe(why), std::memory_order_relaxed);
  last_field_.store(field, std::memory_order_relaxed);
  rejected_.fetch_add(1, std::memory_order_relaxed);
}

void EventLog::resynced(const char* topic) {
  resync_topic_.store(topic, std::memory_order_relaxed);
  resyncs_.fetch_add(1, std::memory_order_relaxed);
}

void EventLog::changed(const char* what, const char* from, const char* to, double t_s) {
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) >= kChanges) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  changes_[head % kChanges] = {what, from, to, t_s};
  head_.store(head + 1, std::memory_order_release);
}

void EventLog::writer(const char* topic, bool took_over, const WriterId& owner, std::uint16_t owner_strength,
                      const WriterId& other, std::uint16_t other_strength) {
  std::lock_guard<std::mutex> lock(writer_mutex_);
  if (writer_count_ == writer_events_.size()) {
    ++writer_dropped_;
    return;
  }
  writer_events_[writer_count_++] = {topic, took_over, owner, other, owner_strength, other_strength};
}

std::string writerText(const WriterId& w) {
  static const char* const kHex = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (i == 12) s += '|';  // participant prefix | entity id
    s += kHex[w[i] >> 4];
    s += kHex[w[i] & 15];
  }
  return s;
}

void EventLog::flush(spdlog::logger& log, std::int64_t now_ns,
                     const std::function<std::string(const WriterId&)>& name_of) {
  {
    std::lock_guard<std::mutex> lock(writer_mutex_);
    const auto who = [&](const WriterId& w, std::uint16_t strength) {
      const std::string name = name_of ? name_of(w) : std::string();
      return fmt::format("{} ({}, strength {})", writerText(w), name.empty() ? "node unknown" : name, strength);
    };
    for (std::size_t i = 0; i < writer_count_; ++i) {
      const WriterEvent& e = writer_events_[i];
      if (e.took_over)
        log.warn("{}: writer {} took over from {}", e.topic, who(e.other, e.other_strength),
                 who(e.owner, e.owner_strength));
      else if (e.other_strength > e.owner_strength)
        log.warn("{}: writer {} is back; {} keeps command (non-revertive) while it lives",
                 e.topic, who(e.other, e.other_strength), who(e.owner, e.owner_strength));
      else if (e.other_strength < e.owner_strength)
        log.info("{}: standby writer {} behind the owner {}: its samples are not used while the owner lives",
                 e.topic, who(e.other, e.other_strength), who(e.owner, e.owner_strength));
      else
        log.warn("{}: a second writer {} on a topic that has one, owned by {}: its samples are not used", e.topic,
                 who(e.other, e.other_strength), who(e.owner, e.owner_strength));
    }
    if (writer_dropped_) log.warn("{} writer events not logged (too many at once)", writer_dropped_);
    writer_count_ = writer_dropped_ = 0;
  }
  const std::uint64_t head = head_.load(std::memory_order_acquire);
  for (std::uint64_t i = tail_.load(std::memory_order_relaxed); i < head; ++i) {
    const Change& c = changes_[i % kChanges];
    log.warn("{}: {} -> {} (t = {:.3f} s)", c.what, c.from, c.to, c.t_s);
  }
  tail_.store(head, std::memory_order_release);
  if (const std::uint64_t d = dropped_.exchange(0, std::memory_order_relaxed))
    log.warn("{} state changes not logged (too many at once)", d);

  if (now_ns - last_log_ns_ < 1'000'000'000) return;  // rejections: at most one line a second
  const std::uint64_t rejected = rejected_.load(std::memory_order_relaxed);
  if (rejected != logged_rejected_) {
    const char* topic = last_topic_.load(std::memory_order_relaxed);
    const char* why = last_why_.load(std::memory_order_relaxed);
    const char* field = last_field_.load(std::memory_order_relaxed);
    log.warn("rejected {} samples in the last {:.1f} s ({} in all); last: {} {}: {}", rejected - logged_rejected_,
             last_log_ns_ ? static_cast<double>(now_ns - last_log_ns_) * 1e-9 : 1.0, rejected, topic ? topic : "?",
             field ? field : "?", why ? why : "?");
    logged_rejected_ = rejected;
  }
  const std::uint64_t resyncs = resyncs_.load(std::memory_order_relaxed);
  if (resyncs != logged_resyncs_) {
    const char* topic = resync_topic_.load(std::memory_order_relaxed);
    log.warn("{}: a writer restarted (sequence resynchronised; {} in all)", topic ? topic : "?", resyncs);
    logged_resyncs_ = resyncs;
  }
  last_log_ns_ = now_ns;
}

}  // namespace fcs::runtime
