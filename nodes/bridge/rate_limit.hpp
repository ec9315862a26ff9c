#pragma once
// --max-rate-hz TOPIC=HZ: passes at most HZ samples a second of a topic (for clients on
// slow links), evenly: a 200 Hz topic limited to 50 Hz passes every fourth sample.
#include <cstdint>

namespace fcs::bridge {

class RateLimit {
 public:
  /// max_hz <= 0: no limit.
  explicit RateLimit(double max_hz = 0.0) : period_ns_(max_hz > 0.0 ? static_cast<std::int64_t>(1e9 / max_hz) : 0) {}

  /// Whether a sample arriving at now_ns (a monotonic clock) passes.
  bool pass(std::int64_t now_ns) {
    if (period_ns_ == 0) return true;
    // A small tolerance: samples of a 200 Hz topic jitter around their 5 ms, and a limit of
    // 100 Hz should pass every second one, not every third when one comes a little early.
    const std::int64_t tolerance_ns = period_ns_ / 10;
    if (started_ && now_ns + tolerance_ns < next_ns_) return false;
    // Keep the grid (no drift below the limit) unless far behind it (after a pause).
    next_ns_ = started_ && now_ns - next_ns_ < period_ns_ ? next_ns_ + period_ns_ : now_ns + period_ns_;
    started_ = true;
    return true;
  }
  bool limited() const { return period_ns_ != 0; }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_ = 0;
  bool started_ = false;
};

}  // namespace fcs::bridge
