// fcs_plant_node: the 6-DOF plant with servos. Owns time: publishes
// fcs/plant/truth, fcs/sensors/clean and fcs/clock for step k, then
//  - lockstep: waits for fcs/actuators/command of step k (bounded, reported) and integrates k -> k+1;
//  - realtime: integrates on its 200 Hz deadline with the newest command (sample-and-hold).
#include <set>

#include "fcs/runtime/latest_box.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

struct StepCommand {
  std::int64_t step = -1;
  Vec3 delta_cmd = Vec3::Zero();
};

int main(int argc, char** argv) {
  const std::string name = "fcs_plant_node";
  CLI::App app{"fcs_plant_node: 6-DOF plant simulator"};
  NodeOptions options;
  addNodeOptions(app, options);
  std::vector<std::string> expect{"fcs_noise_node", "fcs_ekf_node", "fcs_controller_node", "fcs_reference_node"};
  app.add_option("--expect", expect, "lockstep: nodes that must report READY before step 0");
  double start_timeout_s = 30.0;
  app.add_option("--start-timeout", start_timeout_s, "lockstep: give up if the set is not ready after this long [s]");
  if (const int rc = parseNodeCommandLine(app, argc, argv); rc >= 0) return rc;
  return guardedMain(name, [&] {
    const NodeSetup setup = loadNodeSetup(name, options);
    auto log = makeLogger(name, options);
    const ClosedLoop initial(setup.config);  // trims the actual plant exactly as fcs_sim does
    Plant plant = initial.plant();
    Wakeup wakeup;
    installSignalHandlers(wakeup);
    LatestBox<StepCommand> command_box;
    std::mutex ready_mutex;
    std::set<std::string> ready_nodes;

    Participant participant(setup.dds);
    TruthWriter truth(participant, kTopicTruth);
    SensorWriter clean(participant, kTopicSensorsClean);
    TickWriter clock(participant, kTopicClock);
    CommandReader command(participant, kTopicCommand, [&](const msg::ActuatorCommand& m) {
      command_box.write({m.header().step(), fromMsg(m)}, monotonicNs());
      wakeup.notify();
    });
    HealthReader peers(participant, kTopicHealth, [&](const msg::NodeHealth& m) {
      if (m.state() == msg::NODE_READY || m.state() == msg::NODE_RUNNING) {
        std::lock_guard<std::mutex> lock(ready_mutex);
        ready_nodes.insert(m.node().to_string());
      }
      wakeup.notify();
    });
    const bool lockstep = setup.mode == RunMode::kLockstep;
    Executor executor({setup.mode, lockstep ? Drive::kInput : Drive::kTimer, setup.config.plant.Ts_s}, wakeup,
                      stopFlag());
    HealthReporter health(participant, name, executor.stats());
    if (!lockstep) log->info("{}", tryRealtimeScheduling(80));

    const std::int64_t n_steps = scenarioSteps(setup.config);
    const RunTimer timer(options);
    const std::int64_t start_deadline = monotonicNs() + static_cast<std::int64_t>(start_timeout_s * 1e9);
    bool started = false;
    const auto publishSample = [&](const PlantTruth& t) {
      msg::PlantTruth tm = toMsg(t);
      truth.write(tm);
      msg::SimTick tick;
      stampHeader(tick.header(), msg::SIM_TICK_VERSION, simStampNs(t.t_s), t.step);
      tick.t_s(t.t_s);
      clock.write(tick);
      msg::SensorSample sm = toMsg(measureClean(t), t.step);
      clean.write(sm);
    };
    const auto setReady = [&] {
      if (started) return true;
      const bool mine = clean.matchedReaders() > 0 && clock.matchedReaders() > 0 && command.matchedWriters() > 0;
      health.counters().state = mine ? msg::NODE_READY : msg::NODE_STARTING;
      std::lock_guard<std::mutex> lock(ready_mutex);
      for (const std::string& n : expect)
        if (!ready_nodes.count(n)) return false;
      return mine || !lockstep;
    };

    log->info("up: domain {}, {} mode, {} steps", setup.dds.domain, options.mode, n_steps);
    executor.run([&](Event event) {
      if (timer.expired()) return false;
      if (!started) {
        if (!setReady()) {
          if (lockstep && monotonicNs() > start_deadline) throw std::runtime_error("node set not ready in time");
          if (lockstep) std::this_thread::sleep_for(std::chrono::milliseconds(10));
          return true;
        }
        started = true;
        health.counters().state = msg::NODE_RUNNING;
        log->info("node set ready: step 0");
        publishSample(plant.truth());
        return true;
      }
      const std::int64_t k = plant.truth().step;
      if (lockstep) {
        const Stamped<StepCommand>& c = command_box.read();
        if (c.count == 0 || c.value.step != k) {
          if (event == Event::kDeadline) log->warn("waiting for the command of step {}", k);
          return true;
        }
        plant.step(c.value.delta_cmd);
      } else {
        const Stamped<StepCommand>& c = command_box.read();
        plant.step(c.count ? c.value.delta_cmd : initial.plant().truth().servo_rad);
      }
      health.counters().steps++;
      if (lockstep && plant.truth().step >= n_steps) return false;
      publishSample(plant.truth());
      return true;
    });
    log->info("stopping at step {}", plant.truth().step);
    return 0;
  });
}
