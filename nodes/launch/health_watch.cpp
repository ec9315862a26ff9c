#include "health_watch.hpp"

#include "fcs/runtime/clock.hpp"

namespace fcs::launch {

HealthWatch::HealthWatch(const runtime::DdsOptions& options) : participant_(options) {
  // VOLATILE: a report is of now, not of a writer's history
  reader_ = std::make_unique<runtime::HealthReader>(
      participant_, runtime::kTopicHealth,
      [this](const msg::NodeHealth& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        NodeReport& r = reports_[m.node().to_string()];
        r.state = m.state();
        r.steps = m.steps();
        r.overruns = m.overruns();
        r.stale_inputs = m.stale_inputs();
        r.rejected = m.rejected_samples();
        r.foreign = m.foreign_samples();
        r.period_mean_s = m.period_mean_s();
        r.received_ns = runtime::monotonicNs();
        r.ever_ready = r.ever_ready || m.state() != msg::NODE_STARTING;
      },
      "fcs_state_reader");
}

NodeReport HealthWatch::report(const std::string& node) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = reports_.find(node);
  return it == reports_.end() ? NodeReport{} : it->second;
}

void HealthWatch::forget(const std::string& node) {
  std::lock_guard<std::mutex> lock(mutex_);
  reports_.erase(node);
}

}  // namespace fcs::launch
