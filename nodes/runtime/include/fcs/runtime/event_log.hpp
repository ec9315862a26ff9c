#pragma once
// What went wrong, from the threads that must not log: DDS listeners report
// rejected samples and restarted writers, the executor reports failsafe state
// changes. All of it is lock-free and allocation-free (static strings only);
// the health thread turns it into log lines, rejections at most once a second.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <spdlog/logger.h>
#include <string>

#include "fcs/core/validation.hpp"
#include "fcs/core/writer_arbiter.hpp"

namespace fcs::runtime {

/// A writer GUID as text: 24 hex digits of the participant prefix, '|', 8 of the entity id.
std::string writerText(const WriterId& w);

class EventLog {
 public:
  /// Any thread: a sample of `topic` was rejected (`field` names the offending field).
  void rejected(const char* topic, Rejection why, const char* field);
  /// Any thread: a writer of `topic` restarted (its sequence resynchronised).
  void resynced(const char* topic);
  /// Executor thread only: `what` changed from `from` to `to` at `t_s` (sample time).
  void changed(const char* what, const char* from, const char* to, double t_s);
  /// Listener threads (a mutex, no allocation): on single-writer `topic`, writer `other` is
  /// not used because `owner` owns it (took_over false; once per writer), or took it over.
  void writer(const char* topic, bool took_over, const WriterId& owner, std::uint16_t owner_strength,
              const WriterId& other, std::uint16_t other_strength);

  std::uint64_t rejectedCount() const { return rejected_.load(std::memory_order_relaxed); }

  /// Health thread: logs the state changes and writer events, and the rejections when a second
  /// has passed; name_of tells who a writer is (its node, from discovery), when given.
  void flush(spdlog::logger& log, std::int64_t now_ns,
             const std::function<std::string(const WriterId&)>& name_of = {});

 private:
  struct Change {
    const char* what;
    const char* from;
    const char* to;
    double t_s;
  };
  static constexpr std::size_t kChanges = 64;  // single producer, single consumer ring
  std::array<Change, kChanges> changes_{};
  std::atomic<std::uint64_t> head_{0}, tail_{0}, dropped_{0};

  struct WriterEvent {
    const char* topic;
    bool took_over;
    WriterId owner, other;
    std::uint16_t owner_strength, other_strength;
  };
  std::mutex writer_mutex_;
  std::array<WriterEvent, 16> writer_events_{};
  std::size_t writer_count_ = 0, writer_dropped_ = 0;

  std::atomic<std::uint64_t> rejected_{0}, resyncs_{0};
  std::atomic<const char*> last_topic_{nullptr}, last_why_{nullptr}, last_field_{nullptr}, resync_topic_{nullptr};
  std::uint64_t logged_rejected_ = 0, logged_resyncs_ = 0;  // health thread only
  std::int64_t last_log_ns_ = 0;
};

}  // namespace fcs::runtime
