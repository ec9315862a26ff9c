#pragma once
// --max-rate-hz TOPIC=HZ: passes at most HZ samples a second of a topic (for clients on
// slow links), evenly: a 200 Hz topic limited to 50 Hz passes every fourth sample.
#include <cstdint>

namespace fcs::bridge {

class RateLimit {
 public:
  /// max_hz <= 0: no limit.
  explicit RateLimit(double max_hz = 0.0) : period_ns_(max_hz > 0.0 ? static_cast<std::int64_t>(1e9 / max_hz) : 0) {}

  /// Whether a sample published at stamp_ns passes: its header.stamp_ns, the source's own
  /// spacing. By arrival, samples that come in clumps (a bridge starved of CPU by a test beside
  /// it, a clogged link) lose more than the limit takes: clumps every 40 ms passed 25 Hz of 50.
  bool pass(std::int64_t stamp_ns) {
    if (period_ns_ == 0) return true;
    // A small tolerance: samples of a 200 Hz topic jitter around their 5 ms, and a limit of
    // 100 Hz should pass every second one, not every third when one comes a little early.
    const std::int64_t tolerance_ns = period_ns_ / 10;
    const std::int64_t early_ns = next_ns_ - stamp_ns;  // > 0: before the grid's next slot
    if (started_ && early_ns > tolerance_ns && early_ns <= 2 * period_ns_) return false;
    // Keep the grid (no drift below the limit) unless far off it: after a pause, or a clock
    // stepped back (a stamp long before the grid); then a new grid starts here.
    const bool on_grid = started_ && early_ns >= -period_ns_ && early_ns <= tolerance_ns;
    next_ns_ = on_grid ? next_ns_ + period_ns_ : stamp_ns + period_ns_;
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
