#include "fcs/runtime/node.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <spdlog/async.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include "fcs/config/default_dir.hpp"
#include "fcs/config/load.hpp"
#include "fcs/config/preset.hpp"
#include "fcs/runtime/convert.hpp"
#include "fcs/runtime/stop_relay.hpp"
#include "fcs/runtime/teardown_watchdog.hpp"

namespace fcs::runtime {
namespace {

// Atomic stores and one write(2): async-signal-safe. (Waking the executor through
// its mutex here hung nodes on a second SIGTERM during shutdown.) The stop relay's
// thread interrupts the executor's wait, so a stop is seen at once (stop_relay.hpp).
void onSignal(int sig) {
  stopSignal().store(sig);
  stopFlag().store(true);
  relayStopRequest();
}

std::shared_ptr<spdlog::logger> makeLogger(const std::string& node, const NodeOptions& o) {
  spdlog::init_thread_pool(8192, 1);
  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  if (!o.log_dir.empty()) {
    std::filesystem::create_directories(o.log_dir);
    sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>((o.log_dir / (node + ".log")).string(), true));
  }
  auto logger = std::make_shared<spdlog::async_logger>(node, sinks.begin(), sinks.end(), spdlog::thread_pool(),
                                                       spdlog::async_overflow_policy::overrun_oldest);
  logger->set_level(spdlog::level::from_str(o.log_level));
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
  return logger;
}

/// DDS options of a node; the profiles file is checked here, so a bad XML file
/// is a configuration error reported before any entity exists.
DdsOptions ddsOptions(const std::string& node, const NodeOptions& o) {
  DdsOptions d;
  d.profiles_file = o.profiles_file.empty() ? o.config_dir / "dds" / "profiles.xml" : o.profiles_file;
  d.participant_profile = o.profile;
  d.domain = o.domain;
  d.name = node;
  // Lockstep readers also get what was written before they matched (no lost step 0).
  d.reader_profile = o.mode == "lockstep" ? "fcs_lockstep_reader" : "fcs_state_reader";
  d.publish_thread = o.mode == "realtime" && o.publish == "thread";
  d.publisher_fifo_priority = o.sched == "fifo" ? 79 : 0;
  d.secure_dir = o.secure_dir;
  d.strength = o.standby ? kStandbyStrength : kPrimaryStrength;
  d.vehicle = o.vehicle;
  loadProfiles(d.profiles_file);
  checkProfiles(d.profiles_file, d.participant_profile);
  return d;
}

/// Lockstep: the time since the step count last moved, against --start-timeout
/// before the first step and --stall-timeout after it.
class StallWatch {
 public:
  explicit StallWatch(const NodeOptions& o)
      : start_ns_(static_cast<std::int64_t>(o.start_timeout_s * 1e9)),
        stall_ns_(static_cast<std::int64_t>(o.stall_timeout_s * 1e9)),
        since_(monotonicNs()) {}
  /// The timeout passed without a new step: the seconds waited (0: not stalled).
  double check(std::uint64_t steps) {
    const std::int64_t now = monotonicNs();
    if (steps != steps_) {
      steps_ = steps;
      since_ = now;
      return 0.0;
    }
    const std::int64_t limit = steps == 0 ? start_ns_ : stall_ns_;
    return now - since_ > limit ? static_cast<double>(now - since_) * 1e-9 : 0.0;
  }

 private:
  std::int64_t start_ns_, stall_ns_, since_;
  std::uint64_t steps_ = 0;
};

/// Realtime runs end after --duration seconds (never, in lockstep or with 0).
class RunTimer {
 public:
  explicit RunTimer(const NodeOptions& o) {
    if (o.mode == "realtime" && o.duration_s > 0.0)
      end_ns_ = monotonicNs() + static_cast<std::int64_t>(o.duration_s * 1e9);
  }
  bool expired() const { return end_ns_ != 0 && monotonicNs() >= end_ns_; }

 private:
  std::int64_t end_ns_ = 0;
};

/// How long a node's DDS teardown (deleting its entities and participant) may take once
/// its run is over and its samples were acknowledged (or 1 s passed): normally well under
/// 0.1 s. start_nodeset.sh's stop grace (5 s) covers the loop's end, the 1 s wait and this.
constexpr double kTeardownLimitS = 2.0;

/// The node's overrides in the order they apply: its part of --preset, then --param.
std::vector<std::string> nodeOverrides(const std::string& kind, const NodeOptions& o) {
  std::vector<std::string> params;
  if (!o.preset.empty())
    params = config::presetParamsFor(
        config::loadPreset(config::presetPath(o.preset, o.config_dir), o.config_dir, o.scenario), config::nodeFiles(kind));
  params.insert(params.end(), o.params.begin(), o.params.end());
  return params;
}

}  // namespace

struct HealthWriter {
  Writer<msg::NodeHealth, msg::NodeHealthPubSubType> writer;
  explicit HealthWriter(Participant& p) : writer(p, "fcs/health") {}
};

void addNodeOptions(CLI::App& app, NodeOptions& o) {
  o.config_dir = config::defaultConfigDir();
  app.add_option("--config", o.config_dir, "config directory")->check(CLI::ExistingDirectory);
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--profile", o.profile, "participant profile in the XML profiles file");
  app.add_option("--profiles-file", o.profiles_file, "Fast DDS XML profiles (default <config>/dds/profiles.xml)");
  app.add_option("--mode", o.mode, "lockstep or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--log-dir", o.log_dir, "write <node>.log there too");
  app.add_option("--scenario", o.scenario, "scenario name (config/scenarios/NAME.yaml)");
  app.add_option("--duration", o.duration_s,
                 "realtime: run this many seconds (0: until SIGINT/SIGTERM); lockstep: the run's length in sim "
                 "seconds (0: the scenario's duration_s)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--start-timeout", o.start_timeout_s, "lockstep: fail if the first step has not come after this long [s]")
      ->check(CLI::Range(0.1, 86400.0));
  app.add_option("--stall-timeout", o.stall_timeout_s, "lockstep: fail if no new step comes for this long [s]")
      ->check(CLI::Range(0.1, 86400.0));
  app.add_option("--sched", o.sched, "realtime: fifo (SCHED_FIFO 80 + mlockall when permitted) or other (SCHED_OTHER)")
      ->check(CLI::IsMember({"fifo", "other"}));
  app.add_option("--publish", o.publish,
                 "realtime: inline (the executor thread writes to DDS) or thread (a publisher thread per topic does)")
      ->check(CLI::IsMember({"inline", "thread"}));
  app.add_option("--latency-dir", o.latency_dir, "realtime: write latency samples (us, one per line) there at the end");
  // No CLI check on DIR: the participant checks each file and names the one missing (exit 2).
  app.add_flag("--standby", o.standby,
               "hot standby: named <node>_standby, its samples used only while no primary lives (docs/fault-tolerance.md)");
  app.add_option("--vehicle", o.vehicle,
                 "the vehicle this node belongs to, a DDS partition: nodes of other vehicles on the domain never "
                 "match it (docs/fleets.md); '*': a monitor that watches every vehicle")
      ->check(CLI::Validator(
          [](const std::string& v) -> std::string {
            const bool named = !v.empty() && v.size() <= 64 && v.find_first_not_of(
                "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") == std::string::npos;
            return named || v == kEveryVehicle ? std::string()
                                               : "bad vehicle name '" + v + "': allowed 1 to 64 letters, digits, "
                                                 "'_', '-' or '.' (or '*', every vehicle, for a monitor)";
          },
          "NAME"));
  app.add_option("--param", o.params,
                 "FILE.KEY=VALUE: override a key of this node's config file FILE (e.g. controller.c1=0.97, "
                 "controller.filter1.wn_radps=6, ekf.sigma_alpha_deg=0.5, plant.disturbance.d1_radps=[0,0,0]); "
                 "checked as the file is; repeatable")
      ->allow_extra_args(false);  // one value per --param
  app.add_option("--preset", o.preset,
                 "NAME (<config>/presets/NAME.yaml) or FILE: a set of parameter overrides (e.g. fast_roll); the "
                 "node takes its entries for its own config files, before --param");
  app.add_option("--secure", o.secure_dir,
                 "DDS-Security: DIR/ca_cert.pem, DIR/governance.smime, DIR/<node>/ identity and permissions "
                 "(launch_scripts/make_security.sh DIR)");
}

void installSignalHandlers() {
  startStopRelay();
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::atomic<bool>& stopFlag() {
  static std::atomic<bool> flag{false};
  return flag;
}

std::atomic<int>& stopSignal() {
  static std::atomic<int> sig{0};
  return sig;
}

HealthReporter::HealthReporter(Participant& p, const std::string& node, ExecutorStats& executor, EventLog& events,
                               spdlog::logger& log)
    : node_(node),
      name_of_([&p](const WriterId& w) { return p.peerOf(w).name; }),
      executor_(executor),
      events_(events),
      log_(log),
      writer_(std::make_unique<HealthWriter>(p)),
      thread_([this] { loop(); }) {}

void HealthReporter::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(quit_mutex_);
    quit_ = true;
  }
  quit_cv_.notify_all();
  thread_.join();
  events_.flush(log_, monotonicNs() + 1'000'000'000'000);  // what is left, whenever last logged
}

HealthReporter::~HealthReporter() { stop(); }

void HealthReporter::loop() {
  msg::NodeHealth m;
  m.node(node_);
  std::int64_t last_steps = 0, last_t = monotonicNs();
  for (bool quitting = false; !quitting;) {
    {
      // stop() ends the wait at once; the report after it is the last one, with the final counts
      std::unique_lock<std::mutex> lock(quit_mutex_);
      quitting = quit_cv_.wait_for(lock, std::chrono::milliseconds(100), [this] { return quit_; });
    }
    const std::int64_t now = monotonicNs();
    const auto steps = static_cast<std::int64_t>(counters_.steps.load());
    stampHeader(m.header(), msg::NODE_HEALTH_VERSION, realtimeNs(), steps);
    m.state(static_cast<msg::NodeState>(counters_.state.load()));
    m.steps(static_cast<std::uint64_t>(steps));
    m.overruns(executor_.overruns.load());
    m.stale_inputs(counters_.stale_inputs.load());
    m.rejected_samples(counters_.rejected_samples.load());
    m.foreign_samples(counters_.foreign_samples.load());
    m.period_mean_s(steps > last_steps
                        ? static_cast<double>(now - last_t) * 1e-9 / static_cast<double>(steps - last_steps)
                        : 0.0);
    m.lateness_max_s(static_cast<double>(executor_.takeMaxLateness()) * 1e-9);
    char isolated[64];
    isolationText(counters_.isolation.load(), isolated, sizeof isolated);
    m.detail(isolated[0] ? std::string("isolated: ") + isolated : std::string());
    writer_->writer.write(m);
    events_.flush(log_, now, name_of_);
    last_steps = steps;
    last_t = now;
  }
}

NodeContext::NodeContext(const std::string& node_name, const std::string& kind, const NodeOptions& node_options)
    : name(node_name),
      options(node_options),
      config(config::loadFiles(node_options.config_dir, node_options.scenario, config::nodeFiles(kind),
                               nodeOverrides(kind, node_options))),
      mode(node_options.mode == "realtime" ? RunMode::kRealtime : RunMode::kLockstep),
      log(makeLogger(node_name, node_options)),
      participant(ddsOptions(node_name, node_options)),
      run_steps_(node_options.duration_s > 0.0
                     ? std::max<std::int64_t>(1, std::llround(node_options.duration_s / config.plant.Ts_s))
                     : scenarioSteps(config)) {}

int NodeContext::run(Drive drive, const std::function<bool(Event)>& poll, const LoopOptions& loop) {
  ExecutorConfig ec;
  ec.mode = mode;
  ec.drive = drive;
  ec.period_s = config.plant.Ts_s;
  ec.lockstep_wait_s = loop.lockstep_wait_s;
  ec.step_on_listener = loop.step_on_listener;
  // Realtime: the executor thread asks for SCHED_FIFO + mlockall (DDS threads stay SCHED_OTHER).
  if (mode == RunMode::kRealtime)
    log->info("{}", options.sched == "fifo" ? tryRealtimeScheduling(80) : "SCHED_OTHER as asked (--sched other)");
  Executor executor(ec, wakeup, stopFlag());
  health_.emplace(participant, name, executor.stats(), events_, *log);
  const RunTimer timer(options);
  StallWatch stall(options);
  const bool watch = lockstep() && loop.stall_watchdog;
  bool ended = false;  // by poll or --duration, not by a signal
  log->info("up: domain {}, {} mode", options.domain, options.mode);
  executor.run([&](Event e) {
    ended = timer.expired() || !poll(e);
    if (watch && !ended) {
      const std::uint64_t steps = counters().steps.load();
      if (const double waited = stall.check(steps); waited > 0.0)
        throw std::runtime_error("lockstep stalled: no new step for " + std::to_string(static_cast<int>(waited)) +
                                 " s after " + std::to_string(steps) + " steps, waiting for " +
                                 (waiting_for ? waiting_for() : std::string("input")) + " (--" +
                                 (steps == 0 ? "start" : "stall") + "-timeout)");
    }
    return !ended;
  });
  if (mode == RunMode::kRealtime) {
    log->info("wake-up lateness ({}): {}; overruns {}", drive == Drive::kTimer ? "timer" : "input",
              executor.lateness().summary(), executor.stats().overruns.load());
    writeLatency("lateness", executor.lateness());
  }
  {
    const ExecutorStats& s = executor.stats();
    const std::uint64_t all = s.loop_allocations.load(), in_dds = s.loop_dds_allocations.load();
    const std::uint64_t counted = s.wakeups.load() > ec.warmup_iterations ? s.wakeups.load() - ec.warmup_iterations : 0;
    log->info("heap allocations in the loop after {} warm-up iterations: {} of this node's, {} inside Fast DDS "
              "DataWriter::write, in {} iterations",
              ec.warmup_iterations, all - in_dds, in_dds, counted);
  }
  const std::uint64_t steps = health_->counters().steps.load();
  // Every writer (health too) waits for its last samples to be acknowledged before any
  // is deleted: Fast DDS 2.9.1 can spin forever in a reliable writer's periodic heartbeat
  // (StatefulWriter::add_gaps_for_holes_in_history_) that fires while the writer is being
  // deleted, and that heartbeat only runs while a reader has not acknowledged everything.
  health_->stop();
  if (!participant.flush(1.0)) log->warn("some samples were not acknowledged by every reader within 1 s of the end");
  const int sig = stopSignal().load();
  const bool interrupted = !ended && sig != 0 && lockstep() && !loop.signal_ends_run;
  if (interrupted) log->warn("interrupted by signal {} after {} steps, before the end of the lockstep run", sig, steps);
  else log->info("stopping after {} steps", steps);
  const int rc = interrupted ? 128 + sig : 0;
  // A reader that left without acknowledging (a killed peer, or one whose participant is
  // going away right now) keeps the heartbeat running, so the race can still strike.
  armTeardownWatchdog(kTeardownLimitS, rc);
  health_.reset();
  return rc;
}

void NodeContext::writeLatency(const std::string& what, const LatencyLog& samples) const {
  if (options.latency_dir.empty()) return;
  std::filesystem::create_directories(options.latency_dir);
  const std::filesystem::path file = options.latency_dir / (name + "." + what + "_us.txt");
  if (!samples.write(file.string())) log->warn("cannot write {}", file.string());
}

int runNode(const std::string& name, const std::string& description, int argc, char** argv,
            const std::function<void(CLI::App&)>& add_options, const std::function<int(NodeContext&)>& body,
            NodeRole role) {
  CLI::App app{name + ": " + description};
  NodeOptions options;
  addNodeOptions(app, options);
  if (add_options) add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (role == NodeRole::kFlight && options.vehicle == kEveryVehicle) {
    std::fprintf(stderr, "%s: --vehicle '*' (every vehicle) is for monitors such as fcs_topics; a flight node "
                         "belongs to one vehicle: give its name\n", name.c_str());
    return 2;
  }
  installSignalHandlers();  // before any DDS entity: a stop request is never lost
  const std::string node = options.standby ? name + "_standby" : name;
  const auto failed = [&](const std::exception& e) {
    const bool config = dynamic_cast<const config::ConfigError*>(&e) != nullptr;
    std::fprintf(stderr, config ? "%s: %s\n" : "%s: error: %s\n", node.c_str(), e.what());
    return config ? 2 : 1;
  };
  try {
    NodeContext ctx(node, name, options);
    int rc = 0;
    try {
      rc = body(ctx);
    } catch (const std::exception& e) {
      rc = failed(e);
    }
    armTeardownWatchdog(kTeardownLimitS, rc);  // the participant is deleted on the way out
    return rc;
  } catch (const std::exception& e) {  // before the participant existed
    return failed(e);
  }
}

}  // namespace fcs::runtime
