#pragma once
// fcs_launch security: the DDS-Security grants of node sets, from the topics each node
// declares (docs/security.md). launch_scripts/make_security.sh signs what it writes.
#include <filesystem>
#include <string>
#include <vector>

#include "node_set.hpp"

namespace fcs::launch {

/// What one identity (a participant name, DIR/NAME/) may publish and subscribe to.
struct Grant {
  std::string identity;
  std::vector<std::string> publishes, subscribes;  ///< in kTopicTable's order
};

/// The grants of every node of the sets, least privilege:
///  - publishes: what the node declares, plus fcs/health for an fcs node (fcs_options: true,
///    the HealthReporter of every fcs node);
///  - subscribes: what it declares, plus fcs/health for the sensor source (source: true: its
///    start gate waits for every node READY on fcs/health);
///  - a node the set declares `standby: true` (a hot standby may run beside it; the
///    controller and the EKF in the shipped sets) gets NAME_standby with the same grant (the
///    name runNode gives a node started with --standby).
/// A name in more than one set gets the union of its declarations. Sorted by identity.
std::vector<Grant> grantsOf(const std::vector<NodeSet>& sets);

/// The subject of NAME's certificate as make_security.sh makes it (-subj /O=fcs/CN=NAME),
/// in the RFC 2253 form the permissions document names it: CN=NAME,O=fcs.
std::string subjectOf(const std::string& identity);

/// The unsigned permissions document of one grant (default DENY, domains 0..232), in the
/// format make_security.sh signs. not_before / not_after: YYYY-MM-DDTHH:MM:SS (UTC).
std::string permissionsXml(const Grant& g, const std::string& not_before, const std::string& not_after);

struct SecurityOptions {
  std::filesystem::path dir;
  std::vector<std::string> sets;  ///< files or shipped names
  std::filesystem::path config_dir;
  std::string not_before, not_after;  ///< default: a day ago (clock skew), 3650 days from now
  bool overwrite = false;
};

/// fcs_launch security DIR --set ...: writes DIR/NAME/permissions.xml for each grant and
/// prints one line per identity. Exit 0, 1 (cannot write), 2 (bad set file or option).
int securityCommand(const SecurityOptions& o);

}  // namespace fcs::launch
