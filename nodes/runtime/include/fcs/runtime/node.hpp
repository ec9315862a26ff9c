#pragma once
// What every fcs node shares: the common command line, config and DDS setup,
// signal handling, async logging and the 10 Hz fcs/health report.
#include <CLI/CLI.hpp>
#include <atomic>
#include <filesystem>
#include <memory>
#include <spdlog/spdlog.h>
#include <string>
#include <thread>

#include "fcs/core/closed_loop.hpp"
#include "fcs/runtime/dds.hpp"
#include "fcs/runtime/executor.hpp"

namespace fcs::runtime {

struct NodeOptions {
  std::filesystem::path config_dir;
  int domain = 0;
  std::string profile = "fcs_local";
  std::filesystem::path profiles_file;  ///< default: <config>/dds/profiles.xml
  std::string mode = "lockstep";
  std::string log_level = "info";
  std::filesystem::path log_dir;        ///< a log file per node when set
  std::string scenario = "paper";
  double duration_s = 0.0;              ///< realtime: stop after this long (0: until signalled)
};

/// --config DIR --domain N --profile NAME --mode lockstep|realtime --log-level L (+ a few more).
void addNodeOptions(CLI::App& app, NodeOptions& options);

/// Parses argv; returns an exit code to leave with (2 on bad usage) or -1 to go on.
int parseNodeCommandLine(CLI::App& app, int argc, char** argv);

/// Set by SIGINT/SIGTERM.
std::atomic<bool>& stopFlag();
void installSignalHandlers(Wakeup& wakeup);

/// spdlog async logger (console + optional file), named after the node.
std::shared_ptr<spdlog::logger> makeLogger(const std::string& node, const NodeOptions& options);

/// Everything a node needs before it creates DDS entities: the config (throws
/// config::ConfigError) and the executor mode.
struct NodeSetup {
  ClosedLoopConfig config;
  RunMode mode = RunMode::kLockstep;
  DdsOptions dds;
};
NodeSetup loadNodeSetup(const std::string& node, const NodeOptions& options);

/// Publishes fcs/health at 10 Hz from a thread of its own.
class HealthReporter {
 public:
  struct Counters {
    std::atomic<std::uint64_t> steps{0}, stale_inputs{0}, rejected_samples{0};
    std::atomic<int> state{0};  ///< msg::NodeState
  };
  HealthReporter(Participant& participant, const std::string& node, const ExecutorStats& executor);
  ~HealthReporter();
  Counters& counters() { return counters_; }

 private:
  void loop();
  std::string node_;
  const ExecutorStats& executor_;
  Counters counters_;
  std::unique_ptr<struct HealthWriter> writer_;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

/// Realtime runs end after --duration seconds (never, in lockstep or with 0).
class RunTimer {
 public:
  explicit RunTimer(const NodeOptions& o);
  bool expired() const;

 private:
  std::int64_t end_ns_ = 0;
};

/// Runs `body` and maps failures to exit codes: 2 for configuration errors, 1 otherwise.
int guardedMain(const std::string& node, const std::function<int()>& body);

}  // namespace fcs::runtime
