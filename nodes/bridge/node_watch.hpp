#pragma once
// The events fcs_bridge reports to its clients as `status` messages, from what the set
// publishes: a node whose fcs/health stops for longer than lost_after_ns is lost, and back
// when its reports come again; a node's state change (RUNNING -> DEGRADED); the
// controller's mode change (fcs/controller/status). Pure: the caller feeds the decoded
// values and a monotonic clock.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "protocol.hpp"

namespace fcs::bridge {

struct Event {
  StatusLevel level;
  std::string message;
  std::string id;  ///< the kind and its subject: "node-lost:fcs_ekf_node"
};

class NodeWatch {
 public:
  explicit NodeWatch(std::int64_t lost_after_ns = 1'000'000'000) : lost_after_ns_(lost_after_ns) {}

  /// A health report of `node` (state: msg::NodeState) at now_ns.
  std::vector<Event> health(const std::string& node, int state, std::int64_t now_ns);
  /// The nodes whose reports stopped (each reported once until it is back).
  std::vector<Event> check(std::int64_t now_ns);
  /// A controller status with this mode (msg::ControllerMode): an event when it changed.
  std::optional<Event> mode(int mode);

 private:
  struct Node {
    int state = -1;
    std::int64_t last_ns = 0;
    bool lost = false;
  };
  std::int64_t lost_after_ns_;
  std::map<std::string, Node> nodes_;
  int mode_ = -1;
};

}  // namespace fcs::bridge
