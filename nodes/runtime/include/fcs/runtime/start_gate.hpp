#pragma once
// The start gate of a time source (plant, replay): step 0 goes out once every
// expected node has reported READY (or RUNNING) on fcs/health. In lockstep this
// keeps the set from starting without a recorder or a node still being set up;
// no sample can be lost meanwhile either way (lockstep readers are
// TRANSIENT_LOCAL, config/dds/profiles.xml).
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

namespace fcs::runtime {

/// The nodes a hand-started time source waits for by default (its --expect): the set's
/// other flight nodes (config/nodesets/sim.yaml; fcs_launch passes the set's own list).
inline std::vector<std::string> defaultExpect() {
  return {"fcs_noise_node", "fcs_ekf_node", "fcs_controller_node", "fcs_reference_node"};
}

class StartGate {
 public:
  StartGate(NodeContext& ctx, std::vector<std::string> expect);

  bool expects(const std::string& node) const;
  /// The expected nodes that have not reported READY yet, comma-separated ("" when all have).
  std::string missing() const;
  /// What the source waits for before step 0, for its stall message.
  std::string waitingFor() const;

 private:
  const std::vector<std::string> expect_;
  mutable std::mutex mutex_;
  std::set<std::string> ready_;
  HealthReader health_;
};

}  // namespace fcs::runtime
