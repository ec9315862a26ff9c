#pragma once
// fcs_launch run: starts a node set, supervises it by its health and its exit codes,
// stops it, and says how every node ended.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "node_set.hpp"

namespace fcs::launch {

struct RunOptions {
  std::string mode = "lockstep";         ///< lockstep or realtime
  std::string ekf = "in";                ///< the controller's feed
  std::optional<double> duration_s;      ///< realtime: every node runs this long (none or 0: until stopped)
  std::filesystem::path record_dir;      ///< nodes with `when: record` run with ${record} = this
  bool view = false;                     ///< --view: also the nodes with `when: view` (the live view)
  std::string record_format = "mcap";   ///< ${record_format}: the recorder's --format, mcap or csv
  int domain = 0;
  std::string vehicle;                   ///< --vehicle of every node
  std::filesystem::path config_dir;      ///< --config of every node (empty: the nodes' default)
  std::filesystem::path bin_dir;         ///< where the executables are
  std::filesystem::path run_dir;         ///< logs, PIDs, result
  bool respawn = false;                  ///< realtime: restart a dead or silent node
  double health_timeout_s = 2.0;         ///< --respawn: a live node silent on fcs/health this long is hung
  int respawn_max_attempts = 5;          ///< --respawn: restarts in a row before a further death stops the set
  double stop_grace_s = 5.0;             ///< SIGTERM, then SIGKILL after this long
  std::map<std::string, std::string> vars;  ///< --var NAME=VALUE: the set's ${NAME}
  /// --standby NAME,...: also a hot standby of each of these nodes, NAME_standby (the same
  /// command with --standby: writer strength 1, used only while the primary is silent).
  std::vector<std::string> standby;
  /// DDS-Security: every fcs node gets --secure DIR, and the launcher's own participant uses
  /// the identity fcs_launch of DIR (make_security.sh makes it from config/nodesets/tools.yaml).
  std::filesystem::path secure_dir;
};

/// Runs the set; the exit code: 0 the run ended and every node exited 0 (or an open-ended
/// realtime run stopped cleanly on a signal), 1 a node failed, 128 + signal when interrupted.
int runNodeSet(const NodeSet& set, const RunOptions& options);

}  // namespace fcs::launch
