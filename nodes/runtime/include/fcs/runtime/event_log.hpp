#pragma once
// What went wrong, from the threads that must not log: DDS listeners report
// rejected samples and restarted writers, the executor reports failsafe state
// changes. All of it is lock-free and allocation-free (static strings only);
// the health thread turns it into log lines, rejections at most once a second.
#include <array>
#include <atomic>
#include <cstdint>
#include <spdlog/logger.h>

#include "fcs/core/validation.hpp"

namespace fcs::runtime {

class EventLog {
 public:
  /// Any thread: a sample of `topic` was rejected (`field` names the offending field).
  void rejected(const char* topic, Rejection why, const char* field);
  /// Any thread: a writer of `topic` restarted (its sequence resynchronised).
  void resynced(const char* topic);
  /// Executor thread only: `what` changed from `from` to `to` at `t_s` (sample time).
  void changed(const char* what, const char* from, const char* to, double t_s);

  std::uint64_t rejectedCount() const { return rejected_.load(std::memory_order_relaxed); }

  /// Health thread: logs the state changes, and the rejections when a second has passed.
  void flush(spdlog::logger& log, std::int64_t now_ns);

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

  std::atomic<std::uint64_t> rejected_{0}, resyncs_{0};
  std::atomic<const char*> last_topic_{nullptr}, last_why_{nullptr}, last_field_{nullptr}, resync_topic_{nullptr};
  std::uint64_t logged_rejected_ = 0, logged_resyncs_ = 0;  // health thread only
  std::int64_t last_log_ns_ = 0;
};

}  // namespace fcs::runtime
