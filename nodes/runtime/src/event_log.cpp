#include "fcs/runtime/event_log.hpp"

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

void EventLog::flush(spdlog::logger& log, std::int64_t now_ns) {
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
