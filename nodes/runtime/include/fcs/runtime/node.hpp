#pragma once
// What every fcs node shares: the common command line, config and DDS setup,
// signal handling, async logging, the 10 Hz fcs/health report, and the loop
// of a node that turns each new driving sample into one output.
#include <CLI/CLI.hpp>
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <spdlog/spdlog.h>
#include <string>
#include <thread>

#include "fcs/core/closed_loop.hpp"
#include "fcs/runtime/dds.hpp"
#include "fcs/runtime/convert.hpp"
#include "fcs/runtime/executor.hpp"
#include "fcs/runtime/latest_box.hpp"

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

/// Set by SIGINT/SIGTERM.
std::atomic<bool>& stopFlag();

/// A value with the step index of the sample it came from.
template <class T>
struct AtStep {
  std::int64_t step = -1;
  T value{};
};

/// Publishes fcs/health at 10 Hz from a thread of its own.
class HealthReporter {
 public:
  struct Counters {
    std::atomic<std::uint64_t> steps{0}, stale_inputs{0}, rejected_samples{0};
    std::atomic<int> state{0};  ///< msg::NodeState
  };
  HealthReporter(Participant& participant, const std::string& node, ExecutorStats& executor);
  ~HealthReporter();
  Counters& counters() { return counters_; }

 private:
  void loop();
  std::string node_;
  ExecutorStats& executor_;
  Counters counters_;
  std::unique_ptr<struct HealthWriter> writer_;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

/// A running node: config loaded and validated (before any DDS entity exists),
/// logger, signal handling, participant; run() adds the executor and health.
class NodeContext {
 public:
  NodeContext(const std::string& name, const NodeOptions& options);

  const std::string name;
  const NodeOptions options;
  ClosedLoopConfig config;  ///< nodes may adjust it (e.g. the controller's feed) before use
  const RunMode mode;
  std::shared_ptr<spdlog::logger> log;
  Wakeup wakeup;
  Participant participant;

  bool lockstep() const { return mode == RunMode::kLockstep; }
  /// Index of the last step of a lockstep run.
  std::int64_t lastStep() const { return scenarioSteps(config) - 1; }
  HealthReporter::Counters& counters() { return health_->counters(); }

  /// Listener callback: converts each sample, stores it in `box`, and wakes the
  /// executor when `wake` is set.
  template <class Msg, class T, class Convert>
  std::function<void(const Msg&)> storeIn(LatestBox<T>& box, Convert convert, bool wake = true) {
    return [this, &box, convert, wake](const Msg& m) {
      box.write(convert(m), monotonicNs());
      if (wake) wakeup.notify();
    };
  }

  /// Runs the executor until poll returns false, a signal, or --duration; returns the exit code.
  /// In realtime timer mode it logs the wake-up lateness percentiles at the end.
  int run(Drive drive, const std::function<bool(Event)>& poll, double lockstep_wait_s = 0.5);

  /// The loop of a node that publishes one output per new sample of `box`:
  /// reports READY while ready() holds, calls on_sample(sample) -> its step
  /// index, and ends after the last step of a lockstep run.
  template <class T, class Ready, class OnSample>
  int relay(LatestBox<T>& box, Ready ready, OnSample on_sample) {
    std::uint64_t seen = 0;
    return run(Drive::kInput, [&](Event) {
      counters().state = ready() ? msg::NODE_READY : msg::NODE_STARTING;
      const Stamped<T>& in = box.read();
      if (in.count == seen) return true;
      seen = in.count;
      const std::int64_t k = on_sample(in.value);
      counters().steps++;
      return !(lockstep() && k >= lastStep());
    });
  }

 private:
  std::optional<HealthReporter> health_;
};

/// Parses the common command line (plus the node's own options), builds the
/// context and runs body. Exit codes: 0 success, 1 failure, 2 bad usage or configuration.
int runNode(const std::string& name, const std::string& description, int argc, char** argv,
            const std::function<void(CLI::App&)>& add_options, const std::function<int(NodeContext&)>& body);

}  // namespace fcs::runtime
