#include "fcs/runtime/node.hpp"

#include <csignal>
#include <spdlog/async.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include "fcs/config/load.hpp"
#include "fcs/runtime/convert.hpp"

namespace fcs::runtime {
namespace {

Wakeup* g_wakeup = nullptr;

void onSignal(int) {
  stopFlag().store(true);
  // notify() takes a mutex: not async-signal-safe in general, but the executor
  // also polls the flag at every deadline, so a missed wake only delays the stop.
  if (g_wakeup) g_wakeup->notify();
}

}  // namespace

struct HealthWriter {
  Writer<msg::NodeHealth, msg::NodeHealthPubSubType> writer;
  HealthWriter(Participant& p) : writer(p, "fcs/health") {}
};

void addNodeOptions(CLI::App& app, NodeOptions& o) {
  o.config_dir = FCS_DEFAULT_CONFIG_DIR;
  app.add_option("--config", o.config_dir, "config directory")->check(CLI::ExistingDirectory);
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--profile", o.profile, "participant profile in the XML profiles file");
  app.add_option("--profiles-file", o.profiles_file, "Fast DDS XML profiles (default <config>/dds/profiles.xml)");
  app.add_option("--mode", o.mode, "lockstep or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  app.add_option("--log-dir", o.log_dir, "write <node>.log there too");
  app.add_option("--scenario", o.scenario, "scenario name (config/scenarios/NAME.yaml)");
  app.add_option("--duration", o.duration_s, "realtime: run this many seconds (0: until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 86400.0));
}

int parseNodeCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return -1;
}

std::atomic<bool>& stopFlag() {
  static std::atomic<bool> flag{false};
  return flag;
}

void installSignalHandlers(Wakeup& wakeup) {
  g_wakeup = &wakeup;
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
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

NodeSetup loadNodeSetup(const std::string& node, const NodeOptions& o) {
  NodeSetup s;
  s.config = config::loadConfig(o.config_dir, o.scenario);
  s.mode = o.mode == "realtime" ? RunMode::kRealtime : RunMode::kLockstep;
  s.dds.profiles_file = o.profiles_file.empty() ? o.config_dir / "dds" / "profiles.xml" : o.profiles_file;
  s.dds.participant_profile = o.profile;
  s.dds.domain = o.domain;
  s.dds.name = node;
  loadProfiles(s.dds.profiles_file);  // a bad XML file is a configuration error: before any entity exists
  return s;
}

HealthReporter::HealthReporter(Participant& p, const std::string& node, const ExecutorStats& executor)
    : node_(node), executor_(executor), writer_(std::make_unique<HealthWriter>(p)), thread_([this] { loop(); }) {}

HealthReporter::~HealthReporter() {
  quit_.store(true);
  thread_.join();
}

void HealthReporter::loop() {
  msg::NodeHealth m;
  m.node(node_);
  std::int64_t last_steps = 0, last_t = monotonicNs();
  while (!quit_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::int64_t now = monotonicNs();
    const auto steps = static_cast<std::int64_t>(counters_.steps.load());
    stampHeader(m.header(), msg::NODE_HEALTH_VERSION, now, steps);
    m.state(static_cast<msg::NodeState>(counters_.state.load()));
    m.steps(static_cast<std::uint64_t>(steps));
    m.overruns(executor_.overruns.load());
    m.stale_inputs(counters_.stale_inputs.load());
    m.rejected_samples(counters_.rejected_samples.load());
    m.period_mean_s(steps > last_steps ? (static_cast<double>(now - last_t) * 1e-9) / static_cast<double>(steps - last_steps) : 0.0);
    m.lateness_p99_s(static_cast<double>(executor_.last_lateness_ns.load()) * 1e-9);
    writer_->writer.write(m);
    last_steps = steps;
    last_t = now;
  }
}

RunTimer::RunTimer(const NodeOptions& o) {
  if (o.mode == "realtime" && o.duration_s > 0.0) end_ns_ = monotonicNs() + static_cast<std::int64_t>(o.duration_s * 1e9);
}

bool RunTimer::expired() const { return end_ns_ != 0 && monotonicNs() >= end_ns_; }

int guardedMain(const std::string& node, const std::function<int()>& body) {
  try {
    return body();
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", node.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", node.c_str(), e.what());
    return 1;
  }
}

}  // namespace fcs::runtime
