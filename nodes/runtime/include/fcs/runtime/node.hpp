#pragma once
// What every fcs node shares: the common command line, config and DDS setup,
// signal handling, async logging, the 10 Hz fcs/health report, and the loop
// of a node that turns each new driving sample into one output.
#include <CLI/CLI.hpp>
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <spdlog/spdlog.h>
#include <string>
#include <thread>

#include "fcs/core/closed_loop.hpp"
#include "fcs/runtime/dds.hpp"
#include "fcs/runtime/event_log.hpp"
#include "fcs/runtime/convert.hpp"
#include "fcs/runtime/executor.hpp"
#include "fcs/runtime/latest_box.hpp"
#include "fcs/runtime/stop_relay.hpp"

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
  double start_timeout_s = 60.0;        ///< lockstep: fail if the first step has not come after this long
  double stall_timeout_s = 10.0;        ///< lockstep: fail if no step comes for this long after the first
  std::string sched = "fifo";           ///< realtime: fifo (SCHED_FIFO + mlockall when permitted) or other
  std::filesystem::path latency_dir;    ///< realtime: write the latency samples there at the end (bench/)
  std::string publish = "inline";       ///< realtime: inline (the executor writes) or thread (queued_writer.hpp)
  std::filesystem::path secure_dir;     ///< DDS-Security files (make_security.sh); empty: no security
};

/// --config DIR --domain N --profile NAME --mode lockstep|realtime --log-level L (+ a few more).
void addNodeOptions(CLI::App& app, NodeOptions& options);

/// Set by SIGINT/SIGTERM.
std::atomic<bool>& stopFlag();
/// The signal that set stopFlag() (0: none).
std::atomic<int>& stopSignal();

/// Installs the SIGINT/SIGTERM handlers (runNode does, before any DDS entity exists).
void installSignalHandlers();

/// A value with the step index of the sample it came from.
template <class T>
struct AtStep {
  std::int64_t step = -1;
  T value{};
};

/// The step index a relayed input carries.
inline std::int64_t stepOf(const SensorSample& s) { return s.step; }
template <class T>
std::int64_t stepOf(const AtStep<T>& s) {
  return s.step;
}

/// How NodeContext::run treats the end of the loop.
struct LoopOptions {
  double lockstep_wait_s = 0.5;  ///< lockstep: poll(kDeadline) after this long without input
  /// Lockstep: --start-timeout/--stall-timeout apply (off for a node that waits on
  /// purpose, like a recorder that runs until it is stopped).
  bool stall_watchdog = true;
  /// A signal is this node's normal end (exit 0) even in lockstep.
  bool signal_ends_run = false;
};

/// Publishes fcs/health at 10 Hz from a thread of its own.
class HealthReporter {
 public:
  struct Counters {
    std::atomic<std::uint64_t> steps{0}, stale_inputs{0}, rejected_samples{0};
    std::atomic<int> state{0};  ///< msg::NodeState
  };
  HealthReporter(Participant& participant, const std::string& node, ExecutorStats& executor, EventLog& events,
                 spdlog::logger& log);
  ~HealthReporter();
  Counters& counters() { return counters_; }
  /// Ends the publishing thread (idempotent); the writer stays until destruction,
  /// so that the run's end can wait for its last samples to be acknowledged first.
  void stop();

 private:
  void loop();
  std::string node_;
  ExecutorStats& executor_;
  EventLog& events_;
  spdlog::logger& log_;
  Counters counters_;
  std::unique_ptr<struct HealthWriter> writer_;
  std::mutex quit_mutex_;
  std::condition_variable quit_cv_;  ///< stop() ends the 100 ms wait at once
  bool quit_ = false;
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

 private:
  StopSubscription stop_wakes_{wakeup};  ///< a SIGINT/SIGTERM interrupts the executor's wait

 public:
  Participant participant;

  bool lockstep() const { return mode == RunMode::kLockstep; }
  /// Index of the last step of a lockstep run.
  std::int64_t lastStep() const { return scenarioSteps(config) - 1; }
  HealthReporter::Counters& counters() { return health_->counters(); }
  /// Rejections and failsafe changes, logged by the health thread (never by the loop).
  EventLog& events() { return events_; }
  /// Counts a rejected sample on fcs/health and reports it for the throttled log.
  void reject(const char* topic, const Verdict& v, const char* field) {
    counters().rejected_samples++;
    events_.rejected(topic, v.why, field);
  }
  /// CLOCK_MONOTONIC in seconds: the failsafes' clock in realtime (lockstep uses sample time).
  double monotonicS() const { return static_cast<double>(monotonicNs()) * 1e-9; }
  /// What the node is waiting for, for the lockstep stall message (default: its next step).
  std::function<std::string()> waiting_for;

  /// Listener callback: checks each sample's header (sequence, stamps:
  /// validation.hpp StreamCheck), converts it, stores it in `box`, and wakes the
  /// executor when `wake` is set. A rejected sample is counted and never stored;
  /// its content is checked by the core component that consumes it.
  template <class Msg, class T, class Convert>
  std::function<void(const Msg&)> storeIn(const char* topic, LatestBox<T>& box, Convert convert, bool wake = true) {
    auto stream = std::make_shared<StreamCheck>();
    return [this, topic, stream, &box, convert, wake](const Msg& m) {
      const SampleHeader h{m.header().stamp_ns(), m.header().seq()};
      const Verdict v = stream->check(h, realtimeNs(), !lockstep(), config.validation);
      if (!v.ok()) {
        reject(topic, v, "header");
        return;
      }
      const std::uint64_t resyncs = stream->resyncs();
      stream->accept(h);
      if (stream->resyncs() != resyncs) events_.resynced(topic);
      box.write(convert(m), monotonicNs());
      if (wake) wakeup.notify();
    };
  }

  /// Runs the executor until poll returns false, a signal, or --duration; returns the exit code:
  /// 0 when the run ended (poll, --duration, or a signal in realtime), 128+signal when a
  /// lockstep run was interrupted before its end. In lockstep a node that gets no new
  /// step for --stall-timeout (--start-timeout before the first) throws, naming the step.
  /// In realtime timer mode it logs the wake-up lateness percentiles at the end.
  int run(Drive drive, const std::function<bool(Event)>& poll, const LoopOptions& loop = {});

  /// With --latency-dir: writes samples to <dir>/<node>.<what>_us.txt (after the run).
  void writeLatency(const std::string& what, const LatencyLog& samples) const;

  /// The loop of a node that publishes one output per new sample of `box`:
  /// reports READY while ready() holds (its inputs have writers: its outputs need
  /// no check, a late subscriber still gets them in lockstep, TRANSIENT_LOCAL) (RUNNING from the first sample), calls
  /// on_sample(sample), and ends after the last step of a lockstep run. In
  /// lockstep the steps must come in order 0, 1, 2, ...: a repeated step is
  /// dropped (counted as rejected), a skipped one is an error.
  /// In realtime, on_silence(k) is called for step k on each watchdog event of the
  /// executor: a period and a half without a sample, then once a period (once the first one came).
  template <class T, class Ready, class OnSample, class OnSilence>
  int relay(LatestBox<T>& box, Ready ready, OnSample on_sample, OnSilence on_silence) {
    std::uint64_t seen = 0;
    std::int64_t next = 0;
    waiting_for = [&] { return "the input of step " + std::to_string(next); };
    return run(Drive::kInput, [&](Event event) {
      if (next == 0) counters().state = ready() ? msg::NODE_READY : msg::NODE_STARTING;
      const Stamped<T>& in = box.read();
      if (in.count == seen) {
        if (!lockstep() && seen > 0 && event == Event::kDeadline) on_silence(next++);
        return true;
      }
      seen = in.count;
      const std::int64_t k = stepOf(in.value);
      if (lockstep()) {
        if (k < next) {
          counters().rejected_samples++;
          return true;
        }
        if (k > next)
          throw std::runtime_error("lockstep: step " + std::to_string(k) + " came before step " +
                                   std::to_string(next));
      }
      next = k + 1;
      counters().state = msg::NODE_RUNNING;
      on_sample(in.value);
      counters().steps++;
      return !(lockstep() && k >= lastStep());
    });
  }
  template <class T, class Ready, class OnSample>
  int relay(LatestBox<T>& box, Ready ready, OnSample on_sample) {
    return relay(box, ready, on_sample, [](std::int64_t) {});
  }

 private:
  EventLog events_;
  std::optional<HealthReporter> health_;
};

/// Parses the common command line (plus the node's own options), builds the
/// context and runs body. Exit codes: 0 success, 1 failure, 2 bad usage or configuration.
int runNode(const std::string& name, const std::string& description, int argc, char** argv,
            const std::function<void(CLI::App&)>& add_options, const std::function<int(NodeContext&)>& body);

}  // namespace fcs::runtime
