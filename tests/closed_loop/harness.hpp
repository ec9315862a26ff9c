#pragma once
// Test harness that owns simulated time: GIVEN a closed-loop configuration,
// WHEN it runs for some seconds, THEN the recorded samples are checked.
#include <vector>

#include "fcs/core/closed_loop.hpp"
#include "fcs/core/metrics.hpp"

namespace fcs::test {

class ClosedLoopHarness {
 public:
  explicit ClosedLoopHarness(const ClosedLoopConfig& config) : config_(config), loop_(config) {}

  /// Runs until `seconds` more of simulated time have passed or the scenario ends.
  void runSeconds(double seconds);
  void runToEnd() { runSeconds(config_.scenario.duration_s); }

  const std::vector<ClosedLoopSample>& samples() const { return samples_; }
  RunMetrics metrics() const;
  const ClosedLoop& loop() const { return loop_; }

 private:
  ClosedLoopConfig config_;
  ClosedLoop loop_;
  std::vector<ClosedLoopSample> samples_;
};

ClosedLoopConfig paperConfig(ControllerFeed feed);

}  // namespace fcs::test
