#include "node_watch.hpp"

#include "fcs/msg/field_table.hpp"

namespace fcs::bridge {

namespace {

template <class Enum>
std::string enumName(int v) {
  return v >= 0 && static_cast<std::size_t>(v) < Enum::kEnumerators.size() ? Enum::kEnumerators[static_cast<std::size_t>(v)]
                                                                            : "value " + std::to_string(v);
}
std::string stateName(int s) { return enumName<msg::fields::NodeState>(s); }

constexpr int kDegraded = 3;  // msg::NODE_DEGRADED (health.idl)

}  // namespace

std::vector<Event> NodeWatch::health(const std::string& node, int state, std::int64_t now_ns) {
  std::vector<Event> events;
  auto [it, first] = nodes_.try_emplace(node);
  Node& n = it->second;
  if (first) {
    events.push_back({StatusLevel::kInfo, "node " + node + " seen (" + stateName(state) + ")", "node-seen:" + node});
  } else if (n.lost) {
    events.push_back({StatusLevel::kInfo,
                      "node " + node + " back (" + stateName(state) + ") after " +
                          std::to_string((now_ns - n.last_ns) / 1'000'000) + " ms without fcs/health",
                      "node-back:" + node});
  } else if (state != n.state) {
    events.push_back({state == kDegraded ? StatusLevel::kWarning : StatusLevel::kInfo,
                      "node " + node + " " + stateName(n.state) + " -> " + stateName(state), "node-state:" + node});
  }
  n.state = state;
  n.last_ns = now_ns;
  n.lost = false;
  return events;
}

std::vector<Event> NodeWatch::check(std::int64_t now_ns) {
  std::vector<Event> events;
  for (auto& [name, n] : nodes_) {
    if (n.lost || now_ns - n.last_ns <= lost_after_ns_) continue;
    n.lost = true;
    events.push_back({StatusLevel::kError,
                      "node " + name + " lost: no fcs/health for " + std::to_string((now_ns - n.last_ns) / 1'000'000) +
                          " ms (last state " + stateName(n.state) + ")",
                      "node-lost:" + name});
  }
  return events;
}

std::optional<Event> NodeWatch::mode(int mode) {
  if (mode == mode_) return std::nullopt;
  const int before = mode_;
  mode_ = mode;
  const std::string name = enumName<msg::fields::ControllerMode>(mode);
  if (before < 0) return Event{StatusLevel::kInfo, "controller mode " + name, "controller-mode"};
  return Event{mode == 0 ? StatusLevel::kInfo : StatusLevel::kWarning,
               "controller mode " + enumName<msg::fields::ControllerMode>(before) + " -> " + name, "controller-mode"};
}

}  // namespace fcs::bridge
