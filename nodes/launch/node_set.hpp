#pragma once
// A node-set file (config/nodesets/*.yaml): the nodes of a set, each with its executable,
// arguments, role and the topics it publishes and subscribes. fcs_launch reads it; the
// format is in docs/node-sets.md.
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcs::launch {

/// What a node's death means: a flight node's stops the set (or it is restarted under
/// --respawn); a monitor's never stops a flight.
enum class Role { kFlight, kMonitor };

struct NodeDecl {
  std::string name;                     ///< unique in the set; the node's participant name
  std::string exe;                      ///< in the build's nodes/ (default: name), or a path from there
  std::vector<std::string> args;        ///< may hold ${ekf} ${record} ${mode} ${expect} ${expect_csv}
  Role role = Role::kFlight;
  bool source = false;                  ///< the sensor source: started last, waits for every other node
  bool needs_record = false;            ///< started only with --record (when: record)
  bool needs_view = false;              ///< started only with --view (when: view): the live view, fcs_bridge
  bool restart = true;                  ///< restart: on-failure (default) or never, under --respawn
  /// fcs_options: true (default): it takes the options of every fcs node (--mode --domain
  /// --config --duration --vehicle), added by the launcher, and reports on fcs/health;
  /// false: a program of one's own, given its args only.
  bool fcs_options = true;
  /// standby: true: the node may run a hot standby beside it (fcs_launch run --standby NAME,
  /// started as NAME_standby with --standby; its DDS-Security identity is made with the node's).
  bool standby = false;
  std::vector<std::string> publishes, subscribes;
  /// params: overrides of the node's config files, as its --param FILE.KEY=VALUE (like ROS 2
  /// launch parameters), checked exactly as the files are (fcs_launch check and run).
  std::vector<std::string> params;
  int params_line = 0;                  ///< of the params key
  int line = 0;                         ///< of its entry in the file (1-based)
};

struct NodeSet {
  std::filesystem::path file;
  std::string name, description;
  std::vector<NodeDecl> nodes;
  std::vector<std::string> external;    ///< topics published from outside the set
  /// ${NAME} of the args with their defaults (vars:), overridden by fcs_launch --var NAME=VALUE
  std::map<std::string, std::string> vars;
  /// identities_only: true: not a runnable set, the DDS-Security identities of programs the
  /// launcher never starts (config/nodesets/tools.yaml): fcs_launch security reads it, check
  /// parses it, run refuses it.
  bool identities_only = false;
};

/// A node-set file that cannot be used: file:line and what is wrong and allowed.
class SetError : public std::runtime_error {
 public:
  SetError(const std::filesystem::path& file, int line, const std::string& what)
      : std::runtime_error(file.string() + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what) {}
};

/// Parses and checks a node-set file: keys, values, names, topics (every subscribed topic
/// published in the set or declared external; one writer of each single-writer topic).
/// Throws SetError naming the file and line.
NodeSet loadNodeSet(const std::filesystem::path& file);

/// fcs_launch --var NAME=VALUE arguments into out; false (the bad one named on stderr) when one
/// is not NAME=VALUE.
bool parseVars(const std::vector<std::string>& args, std::map<std::string, std::string>& out);

/// The params: of every node, loaded with its config files from config_dir exactly as the
/// node loads them when it starts (fcs::config::checkOverrides, with the scenario its args
/// name, or "paper"); throws SetError naming the
/// file, the line of the params and the config error (what is wrong and what is allowed).
void checkParams(const NodeSet& set, const std::filesystem::path& config_dir);

/// Each executable of the set, resolved in bin_dir; throws SetError for one that is missing.
std::vector<std::filesystem::path> resolveExecutables(const NodeSet& set, const std::filesystem::path& bin_dir);

/// The shipped set of a name (sim, replay, external, sensor_publisher) in config/nodesets,
/// or the path itself when it names a file.
std::filesystem::path findNodeSet(const std::string& name_or_path, const std::filesystem::path& config_dir);

}  // namespace fcs::launch
