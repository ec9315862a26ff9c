// fcs_plant_node: the 6-DOF plant with servos. Owns time: publishes
// fcs/plant/truth, fcs/sensors/clean and fcs/clock for step k, then
//  - lockstep: waits for fcs/actuators/command of step k (bounded, reported) and integrates k -> k+1;
//  - realtime: integrates on its 200 Hz deadline with the newest command (sample-and-hold).
#include <array>
#include <atomic>
#include <set>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

int main(int argc, char** argv) {
  std::vector<std::string> expect{"fcs_noise_node", "fcs_ekf_node", "fcs_controller_node", "fcs_reference_node"};
  double start_timeout_s = 30.0;
  const auto options = [&](CLI::App& app) {
    app.add_option("--expect", expect, "nodes that must report READY before step 0");
    app.add_option("--start-timeout", start_timeout_s, "lockstep: give up if the set is not ready after this long [s]");
  };
  return runNode("fcs_plant_node", "6-DOF plant simulator", argc, argv, options, [&](NodeContext& ctx) {
    const ClosedLoop initial(ctx.config);  // trims the actual plant exactly as fcs_sim does
    Plant plant = initial.plant();
    LatestBox<AtStep<Vec3>> command_box;
    // Realtime chain latency: publish stamp of clean sample k -> command k received here.
    std::array<std::atomic<std::int64_t>, 256> clean_stamp_ns{};
    LatencyLog chain_latency(200 * 600);
    std::mutex ready_mutex;
    std::set<std::string> ready_nodes;

    TruthWriter truth(ctx.participant, kTopicTruth);
    SensorWriter clean(ctx.participant, kTopicSensorsClean);
    TickWriter clock(ctx.participant, kTopicClock);
    CommandReader command(ctx.participant, kTopicCommand, [&](const msg::ActuatorCommand& m) {
      const std::int64_t k = m.header().step();
      command_box.write({k, fromMsg(m)}, monotonicNs());
      ctx.wakeup.notify();
      const std::int64_t sent = clean_stamp_ns[static_cast<std::size_t>(k) % clean_stamp_ns.size()].load();
      if (!ctx.lockstep() && sent > 0) chain_latency.record(realtimeNs() - sent);
    });
    HealthReader peers(ctx.participant, kTopicHealth, [&](const msg::NodeHealth& m) {
      if (m.state() == msg::NODE_READY || m.state() == msg::NODE_RUNNING) {
        std::lock_guard<std::mutex> lock(ready_mutex);
        ready_nodes.insert(m.node().to_string());
      }
      ctx.wakeup.notify();
    });
    const bool lockstep = ctx.lockstep();

    const std::int64_t n_steps = scenarioSteps(ctx.config);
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
      clean_stamp_ns[static_cast<std::size_t>(t.step) % clean_stamp_ns.size()].store(
          static_cast<std::int64_t>(sm.header().stamp_ns()));
      clean.write(sm);
    };
    // Ready when this node's endpoints are matched and every expected node reports READY.
    const auto setReady = [&] {
      const bool mine = clean.matchedReaders() > 0 && clock.matchedReaders() > 0 && command.matchedWriters() > 0;
      ctx.counters().state = mine ? msg::NODE_READY : msg::NODE_STARTING;
      std::lock_guard<std::mutex> lock(ready_mutex);
      for (const std::string& n : expect)
        if (!ready_nodes.count(n)) return false;
      return mine || !lockstep;
    };

    ctx.log->info("{} steps", n_steps);
    const int rc = ctx.run(lockstep ? Drive::kInput : Drive::kTimer, [&](Event event) {
      if (!started) {
        if (!setReady()) {
          if (lockstep && monotonicNs() > start_deadline) throw std::runtime_error("node set not ready in time");
          return true;
        }
        started = true;
        ctx.counters().state = msg::NODE_RUNNING;
        ctx.log->info("node set ready: step 0");
        publishSample(plant.truth());
        return true;
      }
      const std::int64_t k = plant.truth().step;
      const Stamped<AtStep<Vec3>>& c = command_box.read();
      if (lockstep) {
        if (c.count == 0 || c.value.step != k) {
          if (event == Event::kDeadline) ctx.log->warn("waiting for the command of step {}", k);
          return true;
        }
        plant.step(c.value.value);
      } else {
        // Sample-and-hold; until the first command, the trimmed servo positions.
        plant.step(c.count ? c.value.value : initial.plant().truth().servo_rad);
      }
      ctx.counters().steps++;
      if (lockstep && plant.truth().step >= n_steps) return false;
      publishSample(plant.truth());
      return true;
    });
    if (!lockstep) ctx.log->info("chain latency sensor sample -> command at the plant: {}", chain_latency.summary());
    return rc;
  });
}
