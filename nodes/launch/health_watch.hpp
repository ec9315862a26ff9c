#pragma once
// What the launcher knows of its nodes, from fcs/health only (never from log text).
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "fcs/runtime/dds.hpp"
#include "fcs/runtime/topics.hpp"

namespace fcs::launch {

struct NodeReport {
  msg::NodeState state = msg::NODE_STARTING;
  std::uint64_t steps = 0, overruns = 0, stale_inputs = 0, rejected = 0, foreign = 0;
  double period_mean_s = 0.0;
  std::int64_t received_ns = 0;  ///< monotonic time of the last report (0: none yet)
  bool ever_ready = false;       ///< READY (or later) reported once
};

/// Subscribes to fcs/health; the last report of each node by name.
class HealthWatch {
 public:
  explicit HealthWatch(const runtime::DdsOptions& options);
  /// The last report of node (a default one when none came).
  NodeReport report(const std::string& node) const;
  /// Forgets a node's reports (it was restarted: its new process reports anew).
  void forget(const std::string& node);

 private:
  mutable std::mutex mutex_;
  std::map<std::string, NodeReport> reports_;
  runtime::Participant participant_;
  std::unique_ptr<runtime::HealthReader> reader_;
};

}  // namespace fcs::launch
