// fcs_launch: starts, supervises and stops a node set declared in a node-set file
// (config/nodesets/*.yaml, docs/node-sets.md).
//
//   fcs_launch check --set FILE|NAME [--build DIR]
//   fcs_launch run   --set FILE|NAME [--mode lockstep|realtime] [--ekf in|out] [--duration S]
//                    [--record DIR] [--domain N] [--vehicle NAME] [--config DIR] [--build DIR]
//                    [--run-dir DIR] [--var NAME=VALUE ...] [--standby NODE,...] [--secure DIR] [--respawn]
//                    [--health-timeout S] [--respawn-max-attempts N] [--stop-grace S]
//   fcs_launch compose --set FILE|NAME [--secure] [--out FILE] [--var NAME=VALUE ...]
//                                        (docker/compose.yaml is sim's, docker/compose.secure.yaml sim's --secure)
//   fcs_launch security DIR --set FILE|NAME [--set ...] [--not-before T] [--not-after T] [--overwrite]
//
// NAME is a shipped set (sim, replay, external, sensor_publisher); FILE any node-set file.
// Exit codes: 0 success, 1 a node failed, 2 bad usage or set file (nothing started),
// 128 + signal when interrupted.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <unistd.h>

#include "compose.hpp"
#include "fcs/config/default_dir.hpp"
#include "fcs/config/load.hpp"
#include "fcs/runtime/security.hpp"
#include "node_set.hpp"
#include "run.hpp"
#include "security.hpp"

using namespace fcs::launch;
namespace fs = std::filesystem;

namespace {

/// The build's nodes/ directory: --build DIR/nodes, else the directory of this executable.
fs::path binDir(const fs::path& build) {
  if (!build.empty()) return build / "nodes";
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("build/nodes") : self.parent_path();
}

fs::path defaultRunDir() {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", std::gmtime(&now));
  return fs::path("runs") / ("launch-" + std::string(stamp) + "-" + std::to_string(getpid()));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs_launch: start, supervise and stop a node set declared in a node-set file"};
  app.require_subcommand(1);
  std::string set_name;
  fs::path build, config_dir;
  RunOptions o;

  CLI::App* check = app.add_subcommand("check", "check a node-set file; exit 2 naming file:line when it is bad");
  check->add_option("--set", set_name, "node-set file, or a shipped set: sim, replay, external, sensor_publisher")->required();
  check->add_option("--build", build, "build directory holding nodes/fcs_* (default: this executable's)");

  CLI::App* run = app.add_subcommand("run", "start the set, watch it by fcs/health, stop it");
  run->add_option("--set", set_name, "node-set file, or a shipped set: sim, replay, external, sensor_publisher")->required();
  run->add_option("--mode", o.mode, "lockstep or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  run->add_option("--ekf", o.ekf, "the controller's feed: in (the EKF) or out (raw measurements)")
      ->check(CLI::IsMember({"in", "out"}));
  run->add_option("--duration", o.duration_s,
                  "realtime: every node runs this many seconds (0: until SIGINT/SIGTERM); lockstep: the run's length "
                  "in sim seconds (default: the scenario's duration_s)")
      ->check(CLI::Range(0.0, 86400.0));
  run->add_option("--record", o.record_dir, "also start the set's recorder (when: record) writing here");
  run->add_flag("--view", o.view,
                "also start the set's live view (when: view): fcs_bridge, the dashboard and Foxglove's WebSocket at "
                "http://127.0.0.1:8765/ (docs/live-view.md)");
  run->add_option("--record-format", o.record_format,
                  "the recording's ${record_format}: mcap (DIR/run.mcap, Foxglove opens it) or csv (one file a topic)")
      ->check(CLI::IsMember({"mcap", "csv"}));
  run->add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  run->add_option("--vehicle", o.vehicle, "every node's --vehicle (its DDS partition, docs/fleets.md)");
  run->add_option("--config", config_dir, "config directory of every node (default: theirs)")->check(CLI::ExistingDirectory);
  run->add_option("--build", build, "build directory holding nodes/fcs_* (default: this executable's)");
  run->add_option("--run-dir", o.run_dir, "logs, PIDs and the result (default runs/launch-<UTC time>-<pid>)");
  std::vector<std::string> vars;
  run->add_option("--var", vars, "NAME=VALUE: the set's ${NAME} (e.g. --var replay=runs/rec/run.mcap)");
  run->add_option("--secure", o.secure_dir, "DDS-Security: the files of launch_scripts/make_security.sh DIR for every "
                                           "node and for the launcher (docs/security.md)");
  run->add_option("--standby", o.standby, "NODE,...: also a hot standby of each (NODE_standby, docs/fault-tolerance.md)")
      ->delimiter(',');
  run->add_flag("--respawn", o.respawn, "realtime: restart a node that died or stopped reporting on fcs/health");
  run->add_option("--health-timeout", o.health_timeout_s, "--respawn: a node silent on fcs/health this long is hung [s]")
      ->check(CLI::Range(0.3, 600.0));
  run->add_option("--respawn-max-attempts", o.respawn_max_attempts,
                  "--respawn: restarts of a node in a row (it stayed up less than 10 s each) before a further death "
                  "stops the set")
      ->check(CLI::Range(1, 100));
  run->add_option("--stop-grace", o.stop_grace_s, "stopping: SIGTERM, then SIGKILL after this many seconds")
      ->check(CLI::Range(0.0, 600.0));
  SecurityOptions so;
  CLI::App* security = app.add_subcommand(
      "security", "write DIR/NODE/permissions.xml, the DDS-Security grant of each node of the sets (and of its "
                  "standby), from the topics it declares (docs/security.md; make_security.sh signs them)");
  security->add_option("DIR", so.dir, "where the NODE/ directories go")->required();
  security->add_option("--set", so.sets, "node-set file or shipped set (repeat: an identity gets the union)")
      ->required()
      ->allow_extra_args(false);  // one value per --set: `--set sim DIR` leaves DIR to DIR
  security->add_option("--config", so.config_dir, "where shipped sets are (default: the build's config)")
      ->check(CLI::ExistingDirectory);
  security->add_option("--not-before", so.not_before, "grants valid from (UTC YYYY-MM-DDTHH:MM:SS; default a day ago)");
  security->add_option("--not-after", so.not_after, "grants valid until (default 3650 days from now)");
  security->add_flag("--overwrite", so.overwrite, "replace existing permissions.xml files");
  CLI::App* compose = app.add_subcommand("compose", "write the set's docker compose file (docker/compose.yaml is sim's)");
  compose->add_option("--set", set_name, "node-set file, or a shipped set: sim, replay, external, sensor_publisher")->required();
  fs::path compose_out;
  compose->add_option("--out", compose_out, "write it to this file (default: stdout)");
  std::vector<std::string> compose_vars;
  compose->add_option("--var", compose_vars, "NAME=VALUE: the set's ${NAME}, a value in the image");
  bool compose_secure = false;
  compose->add_flag("--secure", compose_secure,
                    "the override file that runs the set with DDS-Security (FCS_SECURITY_DIR mounted read-only)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (security->parsed()) {
      if (so.config_dir.empty()) so.config_dir = fcs::config::defaultConfigDir();
      return securityCommand(so);
    }
    const fs::path file = findNodeSet(set_name, config_dir.empty() ? fcs::config::defaultConfigDir() : config_dir);
    const NodeSet set = loadNodeSet(file);
    if (compose->parsed()) return writeComposeFile(set, set_name, compose_vars, compose_secure, compose_out);
    o.bin_dir = binDir(build);
    if (set.identities_only && !check->parsed())
      throw SetError(file, 0, "identities only (identities_only: true), for fcs_launch security: nothing to run");
    if (!set.identities_only) {
      resolveExecutables(set, o.bin_dir);
      checkParams(set, config_dir.empty() ? fcs::config::defaultConfigDir() : config_dir);
    }
    if (check->parsed()) {
      std::printf("%s: set %s, %zu nodes: ok\n", file.c_str(), set.name.c_str(), set.nodes.size());
      return 0;
    }
    if (o.respawn && o.mode != "realtime") {
      std::fprintf(stderr, "fcs_launch: --respawn applies to realtime runs only: a lockstep run cannot rejoin a "
                           "restarted node mid-run (use --mode realtime, or drop --respawn)\n");
      return 2;
    }
    if (!parseVars(vars, o.vars)) return 2;
    o.config_dir = config_dir;
    if (!o.secure_dir.empty()) {
      o.secure_dir = fs::absolute(o.secure_dir);
      fcs::runtime::securityFiles(o.secure_dir, "fcs_launch");  // a missing file: exit 2 naming it, nothing started
    }
    if (o.run_dir.empty()) o.run_dir = defaultRunDir();
    if (!o.record_dir.empty()) o.record_dir = fs::absolute(o.record_dir);
    return runNodeSet(set, o);
  } catch (const fcs::config::ConfigError& e) {  // (a missing --secure file)
    std::fprintf(stderr, "fcs_launch: %s\n", e.what());
    return 2;
  } catch (const SetError& e) {
    std::fprintf(stderr, "fcs_launch: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs_launch: error: %s\n", e.what());
    return 1;
  }
}
