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
#include "fcs/msg/pubsub_types.hpp"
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
  /// A hot standby (writer_arbiter.hpp): the node's name gets "_standby", its writers strength 1
  /// (a primary's: 2), so consumers use its samples only while no primary lives.
  bool standby = false;
  /// The vehicle (DDS partition) of the node (DdsOptions::vehicle); "" the default partition.
  std::string vehicle;
  /// --param FILE.KEY=VALUE overrides of the node's config files (fcs::config::loadFiles).
  std::vector<std::string> params;
  /// --preset NAME|FILE (fcs/config/preset.hpp): its entries for the node's files apply before --param.
  std::string preset;
};

/// What a node is to a vehicle: a flight node belongs to one vehicle; a monitor may
/// watch every vehicle (--vehicle '*').
enum class NodeRole { kFlight, kMonitor };

/// The ownership strength of a primary node's writers and of a standby's.
constexpr std::uint16_t kPrimaryStrength = 2, kStandbyStrength = 1;

/// --config DIR --domain N --profile NAME --mode lockstep|realtime --log-level L --param F.K=V (+ a few more).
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
  /// Lockstep: poll on the DDS listener thread that stored the input (ExecutorConfig::
  /// step_on_listener), for a flight node whose poll is one short step; not for a tool
  /// whose poll writes files (it would hold up that participant's reception).
  bool step_on_listener = false;
};

/// Publishes fcs/health at 10 Hz from a thread of its own.
class HealthReporter {
 public:
  struct Counters {
    std::atomic<std::uint64_t> steps{0}, stale_inputs{0}, rejected_samples{0}, foreign_samples{0};
    std::atomic<int> state{0};  ///< msg::NodeState
    /// The controller: isolationCode (fdi.hpp) of the channels its estimate has isolated; fcs/health's detail.
    std::atomic<std::uint16_t> isolation{0};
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
  std::function<std::string(const WriterId&)> name_of_;  ///< a writer's node, for the log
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
  /// Loads the config files of `kind` (the executable: fcs::config::nodeFiles) with --param.
  NodeContext(const std::string& name, const std::string& kind, const NodeOptions& options);

  const std::string name;
  const NodeOptions options;
  /// Nodes may adjust it (e.g. the controller's feed) before use. Only the parts of the
  /// node's files (fcs::config::nodeFiles) are loaded; the others hold the core's defaults.
  ClosedLoopConfig config;
  const RunMode mode;
  std::shared_ptr<spdlog::logger> log;
  Wakeup wakeup;

 private:
  StopSubscription stop_wakes_{wakeup};  ///< a SIGINT/SIGTERM interrupts the executor's wait

 public:
  Participant participant;

  bool lockstep() const { return mode == RunMode::kLockstep; }
  /// A hot standby: nothing waits for it, so in lockstep it may miss a step (skipped, counted stale).
  bool standby() const { return options.standby; }
  /// The steps of a lockstep run: --duration seconds of sim time when given (the launcher's
  /// option of the whole set), else the scenario's duration_s.
  std::int64_t runSteps() const { return run_steps_; }
  /// Index of the last step of a lockstep run.
  std::int64_t lastStep() const { return run_steps_ - 1; }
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

  /// The reader's sink of a single-writer topic: follows one writer (WriterArbiter: the
  /// strongest live one; a second writer's or a standby's samples are counted in
  /// foreign_samples and not used, each such writer logged once with its node), checks each
  /// sample's header against that writer's own sequence and stamps (validation.hpp
  /// StreamCheck), converts it, stores it in `box`, and wakes the executor when `wake` is
  /// set, then calls stored(m). A rejected sample is counted and never stored; its content is
  /// checked by the core component that consumes it.
  template <class Msg, class T, class Convert, class Stored = void (*)(const Msg&)>
  SampleSink<Msg> storeIn(const char* topic, LatestBox<T>& box, Convert convert, bool wake = true,
                          Stored stored = [](const Msg&) {}) {
    auto writers = std::make_shared<TopicWriters>(arbiterConfig());
    SampleSink<Msg> sink;
    sink.on_sample = [this, topic, writers, &box, convert, wake, stored](const Msg& m, const WriterId& w) {
      {
        std::lock_guard<std::mutex> lock(writers->mutex);
        const bool had_owner = writers->arbiter.hasOwner();
        const WriterId before = had_owner ? writers->arbiter.owner() : WriterId{};
        const std::uint16_t before_strength = had_owner ? writers->arbiter.ownerStrength() : 0;
        const WriterArbiter::Verdict verdict = writers->arbiter.admit(w, m.header().strength(), m.header().step(),
                                                                          monotonicS());
        if (verdict == WriterArbiter::Verdict::kForeign) {
          counters().foreign_samples++;
          if (writers->arbiter.hasOwner() && writers->firstForeign(w))  // (lockstep: maybe no owner yet)
            events_.writer(topic, false, writers->arbiter.owner(), writers->arbiter.ownerStrength(), w,
                           m.header().strength());
          return;
        }
        if (verdict == WriterArbiter::Verdict::kTakeOver && had_owner)
          events_.writer(topic, true, before, before_strength, w, m.header().strength());
        const SampleHeader h{m.header().stamp_ns(), m.header().seq()};
        StreamCheck& stream = writers->stream(w);
        const Verdict v = stream.check(h, realtimeNs(), !lockstep(), config.validation);
        if (!v.ok()) {
          reject(topic, v, "header");
          return;
        }
        const std::uint64_t resyncs = stream.resyncs();
        stream.accept(h);
        if (stream.resyncs() != resyncs) events_.resynced(topic);
      }
      box.write(convert(m), monotonicNs());
      if (wake) wakeup.notify();
      stored(m);
    };
    sink.on_match = [this, writers](const WriterId& w, bool matched) {
      std::lock_guard<std::mutex> lock(writers->mutex);
      if (matched) writers->arbiter.matched(w, participant.peerOf(w).strength);
      else writers->arbiter.left(w);
    };
    return sink;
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
  /// dropped (counted as rejected), a skipped one is an error (a standby's: counted stale).
  /// In realtime, on_silence() is called on each watchdog event of the executor: a period
  /// and a half without a sample, then once a period (once the first one came).
  template <class T, class Ready, class OnSample, class OnSilence>
  int relay(LatestBox<T>& box, Ready ready, OnSample on_sample, OnSilence on_silence) {
    LoopOptions loop;
    loop.step_on_listener = true;
    std::uint64_t seen = 0;
    std::int64_t next = 0;
    waiting_for = [&] { return "the input of step " + std::to_string(next); };
    return run(Drive::kInput, [&](Event event) {
      if (next == 0) counters().state = ready() ? msg::NODE_READY : msg::NODE_STARTING;
      const Stamped<T>& in = box.read();
      if (in.count == seen) {
        if (!lockstep() && seen > 0 && event == Event::kDeadline) on_silence();
        return true;
      }
      seen = in.count;
      const std::int64_t k = stepOf(in.value);
      if (lockstep()) {
        if (k < next) {
          counters().rejected_samples++;
          return true;
        }
        if (k > next && standby()) counters().stale_inputs += static_cast<std::uint64_t>(k - next);
        else if (k > next)
          throw std::runtime_error("lockstep: step " + std::to_string(k) + " came before step " +
                                   std::to_string(next));
      }
      next = k + 1;
      counters().state = msg::NODE_RUNNING;
      on_sample(in.value);
      counters().steps++;
      return !(lockstep() && k >= lastStep());
    }, loop);
  }
  template <class T, class Ready, class OnSample>
  int relay(LatestBox<T>& box, Ready ready, OnSample on_sample) {
    return relay(box, ready, on_sample, [] {});
  }

 private:
  /// The writers of one single-writer topic: the arbiter and each writer's stream check
  /// (the oldest slot is reused past kMaxWriters), under a mutex (listener threads).
  struct TopicWriters {
    explicit TopicWriters(const ArbiterConfig& c) : arbiter(c) {}
    std::mutex mutex;
    WriterArbiter arbiter;
    std::array<WriterId, WriterArbiter::kMaxWriters> ids{};
    std::array<StreamCheck, WriterArbiter::kMaxWriters> streams{};
    std::array<bool, WriterArbiter::kMaxWriters> reported{};
    std::size_t used = 0, next = 0;
    std::size_t slot(const WriterId& w) {
      for (std::size_t i = 0; i < used; ++i)
        if (ids[i] == w) return i;
      const std::size_t i = used < ids.size() ? used++ : next++ % ids.size();
      ids[i] = w;
      streams[i] = StreamCheck{};
      reported[i] = false;
      return i;
    }
    StreamCheck& stream(const WriterId& w) { return streams[slot(w)]; }
    /// True the first time this writer's sample was not used.
    bool firstForeign(const WriterId& w) {
      const std::size_t i = slot(w);
      const bool first = !reported[i];
      reported[i] = true;
      return first;
    }
  };
  ArbiterConfig arbiterConfig() const {
    ArbiterConfig c;
    c.lockstep = lockstep();
    c.standby_lease_s = 1.5 * config.plant.Ts_s;  // as the executor's watchdog: the first overdue sample
    return c;
  }

  EventLog events_;
  std::optional<HealthReporter> health_;
  const std::int64_t run_steps_;  ///< runSteps(), once (relay checks it every step)
};

/// Parses the common command line (plus the node's own options), builds the
/// context and runs body. Exit codes: 0 success, 1 failure, 2 bad usage or configuration.
int runNode(const std::string& name, const std::string& description, int argc, char** argv,
            const std::function<void(CLI::App&)>& add_options, const std::function<int(NodeContext&)>& body,
            NodeRole role = NodeRole::kFlight);

}  // namespace fcs::runtime
