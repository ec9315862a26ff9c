// fcs_monitor_node: watches a flying set from fcs/health and fcs/actuators/command, and says
// at once what a flight engineer must know: a node lost (no fcs/health for 1 s) or back, a
// node's state changing, the command stream stalling (realtime: no command for 3 periods)
// or its mode changing; once a second, a line with every node's state and rate.
// A monitor (docs/adding-a-node.md): it never commands, and its death never stops a flight.
#include <map>
#include <mutex>
#include <string>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

constexpr std::int64_t kLostNs = 1'000'000'000;     // a node reports at 10 Hz: 10 reports missed
constexpr std::int64_t kSummaryNs = 1'000'000'000;

struct Seen {
  msg::NodeState state = msg::NODE_STARTING;
  double period_mean_s = 0.0;
  std::int64_t last_ns = 0;
  bool lost = false;
};

/// What the listeners saw (their threads), read by the loop.
class Watch {
 public:
  void health(const msg::NodeHealth& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    Seen& s = nodes_[m.node().to_string()];
    s.state = m.state();
    s.period_mean_s = m.period_mean_s();
    s.last_ns = monotonicNs();
  }
  void command(const msg::ActuatorCommand& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_command_ns_ = monotonicNs();
    mode_ = m.mode();
    ++commands_;
  }
  template <class F>
  void with(F f) {
    std::lock_guard<std::mutex> lock(mutex_);
    f(nodes_, last_command_ns_, mode_, commands_);
  }

 private:
  std::mutex mutex_;
  std::map<std::string, Seen> nodes_;
  std::int64_t last_command_ns_ = 0;
  msg::ControllerMode mode_ = msg::MODE_NOMINAL;
  std::uint64_t commands_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  return runNode("fcs_monitor_node", "watch the set: nodes lost or back, state and mode changes, command stalls",
                 argc, argv, nullptr, [&](NodeContext& ctx) {
    Watch watch;
    HealthReader health(ctx.participant, kTopicHealth, [&](const msg::NodeHealth& m) { watch.health(m); });
    CommandReader command(ctx.participant, kTopicCommand, [&](const msg::ActuatorCommand& m) { watch.command(m); });
    const bool realtime = ctx.mode == RunMode::kRealtime;
    const auto stall_ns = static_cast<std::int64_t>(3 * ctx.config.plant.Ts_s * 1e9);
    std::map<std::string, msg::NodeState> states;
    msg::ControllerMode mode = msg::MODE_NOMINAL;
    bool stalled = false;
    std::int64_t stall_from = 0, next_summary = monotonicNs() + kSummaryNs;
    std::uint64_t commands_at_summary = 0;
    LoopOptions loop;
    loop.lockstep_wait_s = 0.05;    // (looks every 50 ms at least, whatever comes)
    loop.stall_watchdog = false;    // a monitor runs until the set stops it
    loop.signal_ends_run = true;
    return ctx.run(
        Drive::kInput,
        [&](Event) {
          const std::int64_t now = monotonicNs();
          watch.with([&](std::map<std::string, Seen>& nodes, std::int64_t last_command, msg::ControllerMode m,
                         std::uint64_t commands) {
            for (auto& [name, s] : nodes) {
              if (!s.lost && now - s.last_ns > kLostNs) {
                s.lost = true;
                ctx.log->warn("lost: {} (no fcs/health for {:.1f} s; it was {})", name,
                              static_cast<double>(now - s.last_ns) * 1e-9, nodeStateName(s.state));
              } else if (s.lost && now - s.last_ns <= kLostNs) {
                s.lost = false;
                ctx.log->info("back: {} ({})", name, nodeStateName(s.state));
              }
              const auto it = states.find(name);
              if (it != states.end() && it->second != s.state)
                ctx.log->info("{}: {} -> {}", name, nodeStateName(it->second), nodeStateName(s.state));
              states[name] = s.state;
            }
            if (commands > 0 && m != mode) {
              ctx.log->warn("controller mode {} -> {}", controllerModeName(mode), controllerModeName(m));
              mode = m;
            }
            if (realtime && last_command != 0) {
              if (!stalled && now - last_command > stall_ns) {
                stalled = true;
                stall_from = last_command;
                ctx.log->warn("fcs/actuators/command stalled: none for {:.0f} ms", static_cast<double>(now - last_command) * 1e-6);
              } else if (stalled && last_command > stall_from) {
                stalled = false;
                ctx.log->info("fcs/actuators/command back after {:.0f} ms", static_cast<double>(last_command - stall_from) * 1e-6);
              }
            }
            if (now >= next_summary) {
              std::string line;
              for (const auto& [name, s] : nodes)
                line += fmt::format("{}{} {} {:.0f} Hz", line.empty() ? "" : ", ", name,
                                    s.lost ? "LOST" : nodeStateName(s.state), s.period_mean_s > 0 ? 1.0 / s.period_mean_s : 0.0);
              ctx.log->info("{}; commands {} in the last second, mode {}", line.empty() ? "no node seen" : line,
                            commands - commands_at_summary, controllerModeName(mode));
              commands_at_summary = commands;
              next_summary = now + kSummaryNs;
            }
            ctx.counters().state = msg::NODE_RUNNING;  // (it needs no peer to watch)
            ctx.counters().steps = commands;
          });
          return true;
        },
        loop);
  }, NodeRole::kMonitor);
}
