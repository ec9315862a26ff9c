#include "harness.hpp"

#include <cmath>

namespace fcs::test {

void ClosedLoopHarness::runSeconds(double seconds) {
  const auto n = static_cast<std::int64_t>(std::llround(seconds / config_.plant.Ts_s));
  for (std::int64_t i = 0; i < n && !loop_.done(); ++i) samples_.push_back(loop_.step());
}

RunMetrics ClosedLoopHarness::metrics() const {
  std::vector<MetricsSample> rows;
  rows.reserve(samples_.size());
  for (const ClosedLoopSample& s : samples_) rows.push_back(metricsSample(s));
  return computeMetrics(rows, metricsConfig(config_));
}

ClosedLoopConfig paperConfig(ControllerFeed feed) {
  ClosedLoopConfig c;  // defaults are the spec's numbers (checked against config/ by the config tests)
  c.feed = feed;
  return c;
}

}  // namespace fcs::test
