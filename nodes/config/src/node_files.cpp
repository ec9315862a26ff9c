// Which config files each fcs node loads (fcs/config/load.hpp nodeFiles): what its
// main.cpp and NodeContext use of fcs::ClosedLoopConfig, so that a broken file stops
// only the nodes that need it.
#include <map>

#include "fcs/config/load.hpp"

namespace fcs::config {

std::vector<std::string> nodeFiles(const std::string& node) {
  // airframe and plant (the sample period: every executor's) are every node's. failsafe:
  // its validation checks every sample a node reads (NodeContext::storeIn). scenario: the
  // length of a lockstep run (NodeContext::lastStep) and the trim.
  static const std::map<std::string, std::vector<std::string>> kNodes = {
      {"fcs_plant_node", {"airframe", "actuators", "plant", "failsafe", "scenario"}},
      {"fcs_noise_node", {"airframe", "plant", "noise", "failsafe", "scenario"}},
      {"fcs_ekf_node", {"airframe", "plant", "ekf", "failsafe", "scenario"}},
      {"fcs_controller_node", {"airframe", "plant", "controller", "failsafe", "scenario"}},
      {"fcs_reference_node", {"airframe", "plant", "failsafe", "scenario"}},  // plant: the actual plant's trim
      {"fcs_replay", {"airframe", "plant", "failsafe", "scenario"}},
      {"fcs_record", {"airframe", "plant"}},
      {"fcs_echo", {"airframe", "plant"}},
      {"fcs_fault", {"airframe", "plant"}},
      {"fcs_topics", {"airframe", "plant"}},
      {"fcs_top", {"airframe", "plant"}},
      {"fcs_hop_probe", {"airframe", "plant"}},  // bench/
  };
  const auto it = kNodes.find(node);
  if (it != kNodes.end()) return it->second;
  // A node of one's own (docs/adding-a-node.md) needs no entry: it gets what every node that
  // reads topics needs, and no component's file (add it here if it uses one).
  return {"airframe", "plant", "failsafe", "scenario"};
}

}  // namespace fcs::config
