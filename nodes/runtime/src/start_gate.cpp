#include "fcs/runtime/start_gate.hpp"

#include <algorithm>

namespace fcs::runtime {

StartGate::StartGate(NodeContext& ctx, std::vector<std::string> expect)
    : expect_(std::move(expect)), health_(ctx.participant, kTopicHealth, [this, &ctx](const msg::NodeHealth& m) {
        if (m.state() == msg::NODE_READY || m.state() == msg::NODE_RUNNING) {
          std::lock_guard<std::mutex> lock(mutex_);
          ready_.insert(m.node().to_string());
        }
        ctx.wakeup.notify();
      }) {}

bool StartGate::expects(const std::string& node) const {
  return std::find(expect_.begin(), expect_.end(), node) != expect_.end();
}

std::string StartGate::missing() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out;
  for (const std::string& n : expect_)
    if (!ready_.count(n)) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string StartGate::waitingFor() const {
  const std::string m = missing();
  return m.empty() ? "this node's DDS endpoints to match" : "READY from " + m;
}

}  // namespace fcs::runtime
