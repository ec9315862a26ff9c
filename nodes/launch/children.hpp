#pragma once
// The processes fcs_launch starts: each with its log, none outliving the launcher.
#include <filesystem>
#include <string>
#include <sys/types.h>
#include <vector>

namespace fcs::launch {

/// Starts argv[0] with stdout and stderr to log (truncated), SIGTERM on the launcher's death
/// (PR_SET_PDEATHSIG: a launcher killed with SIGKILL leaves no node behind; the node stops
/// as on any SIGTERM, removing its shared-memory segments), and the default signal mask.
/// A restarted node (restart >= 1) has FCS_RESTART=restart in its environment (fcs_record
/// then writes a new part instead of overwriting the recording). Returns the PID; throws
/// when fork fails.
pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& log, int restart = 0);

/// How a waited-for process ended: "exited 3", "was killed by SIGKILL (exit 137)".
std::string describeStatus(int wait_status);

/// The exit code a shell would give: the code, or 128 + the signal.
int shellCode(int wait_status);

/// The last n lines of a file (for the message that names a failed node).
std::string tail(const std::filesystem::path& file, int n);

/// Field 22 of /proc/PID/stat (the start time), so that stop_nodeset.sh can tell a reused PID.
std::string startTicks(pid_t pid);

}  // namespace fcs::launch
