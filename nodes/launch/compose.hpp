#pragma once
// fcs_launch compose: the docker compose file of a node set (docker/compose.yaml is the
// one of the set sim). Every service comes from a node of the set: its name, executable,
// arguments, which node is the source and which start only with --record. The generator
// owns what is the same for every set: the image and its build, the shared namespaces of
// the local set, the capabilities, the FCS_* environment variables and their defaults, the
// recordings volume and the multihost profile (docs/node-sets.md, docker/README.md).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "node_set.hpp"

namespace fcs::launch {

struct ComposeOptions {
  /// How the set was named on the command line (`--set sim`), for the header's regenerate
  /// command; empty: the set's name.
  std::string set_arg;
  /// --var NAME=VALUE: the set's ${NAME}, over its vars: defaults (as fcs_launch run's)
  std::map<std::string, std::string> vars;
  /// --secure: the override file that runs the same services with DDS-Security (--secure and
  /// the security files mounted read-only; docker/compose.secure.yaml is sim's)
  bool secure = false;
};

/// The compose file of the set, as text: stable (the same set gives the same bytes) and
/// accepted by Compose v1 (docker-compose 1.29, Debian 12) and v2: no top-level `name:`.
/// Throws SetError for a set that cannot be a compose file (a node name that is not a
/// service name, an argument naming ${vehicle} or a ${NAME} with no default).
std::string composeFile(const NodeSet& set, const ComposeOptions& options = {});

/// fcs_launch compose: the compose file of SET (with SECURE its secure override) written to OUT
/// (empty: stdout), the header naming SET_ARG; VARS as NAME=VALUE. The exit code: 0, 2 for a
/// bad --var, 1 when OUT cannot be written (naming it).
int writeComposeFile(const NodeSet& set, const std::string& set_arg, const std::vector<std::string>& vars,
                     bool secure, const std::filesystem::path& out);

}  // namespace fcs::launch
