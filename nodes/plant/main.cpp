// fcs_plant_node: the 6-DOF plant with servos. Owns time: publishes
// fcs/plant/truth, fcs/sensors/clean and fcs/clock for step k, then
//  - lockstep: waits for fcs/actuators/command of step k (bounded, reported) and integrates k -> k+1;
//  - realtime: integrates on its 200 Hz deadline with the newest command (sample-and-hold).
// The command passes the actuator-side failsafe first (failsafe.hpp SurfaceFailsafe):
// a stale or rejected command is held, then the surfaces ramp to trim.
#include <array>
#include <atomic>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/start_gate.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

/// A command as the plant takes it: its step, the surfaces, and its header stamp (which writer's it was).
struct CommandIn {
  std::int64_t step = -1;
  Vec3 value = Vec3::Zero();
  std::uint64_t stamp_ns = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> expect = runtime::defaultExpect();
  const auto options = [&](CLI::App& app) {
    app.add_option("--expect", expect, "nodes that must report READY before step 0");
  };
  return runNode("fcs_plant_node", "6-DOF plant simulator", argc, argv, options, [&](NodeContext& ctx) {
    // The plant of fcs_sim's ClosedLoop: the actual plant, trimmed (the node loads no EKF or controller config).
    const TrimResult trim = trimActualPlant(ctx.config.plant, ctx.config.scenario.trim);
    Plant plant(ctx.config.plant, trimPlantState(trim, ctx.config.plant.actuator), trim.thrust_N);
    SurfaceFailsafe surfaces(ctx.config.plant.Ts_s, plant.truth().servo_rad, ctx.config.validation,
                             ctx.config.failsafe);
    LatestBox<CommandIn> command_box;
    std::uint64_t flown_stamp_ns = 0;  // of the last command the failsafe took
    std::uint64_t seen_command = 0;
    // Realtime chain latency: publish stamp of clean sample k -> command k received here.
    std::array<std::atomic<std::int64_t>, 256> clean_stamp_ns{};
    std::atomic<std::int64_t> last_clean_step{-1};  // the newest step whose stamp is in clean_stamp_ns
    LatencyLog chain_latency(200 * 600);

    TruthWriter truth(ctx.participant, kTopicTruth);
    SensorWriter clean(ctx.participant, kTopicSensorsClean);
    TickWriter clock(ctx.participant, kTopicClock);
    const auto latency = [&](const msg::ActuatorCommand& m) {  // of the commands used (the owner's)
      const std::int64_t k = m.header().step();
      // Only a command of a step whose clean sample is still in the ring: a controller on its
      // watchdog (hold trim) counts steps on past the newest sample, and its slot is 256 steps old.
      const std::int64_t newest = last_clean_step.load();
      const std::int64_t sent = clean_stamp_ns[static_cast<std::size_t>(k) % clean_stamp_ns.size()].load();
      if (!ctx.lockstep() && sent > 0 && k <= newest && newest - k < static_cast<std::int64_t>(clean_stamp_ns.size()))
        chain_latency.record(realtimeNs() - sent);
    };
    CommandReader command(ctx.participant, kTopicCommand,
                          ctx.storeIn<msg::ActuatorCommand>(
                              kTopicCommand, command_box,
                              [](const msg::ActuatorCommand& m) {
                                return CommandIn{m.header().step(), fromMsg(m), m.header().stamp_ns()};
                              },
                              true, latency));
    const StartGate gate(ctx, expect);
    const bool lockstep = ctx.lockstep();
    // fcs_record is the only reader of fcs/plant/truth: wait for it to have matched this writer.
    const bool recorded = gate.expects("fcs_record");

    const std::int64_t n_steps = ctx.runSteps();
    bool started = false;
    ctx.waiting_for = [&] {
      return started ? "the command of step " + std::to_string(plant.truth().step) : gate.waitingFor();
    };
    const auto publishSample = [&](const PlantTruth& t) {
      msg::PlantTruth tm = toMsg(t);
      for (std::size_t i = 0; i < 3; ++i)  // what the plant flew on
        tm.delta_cmd_rad()[i] = surfaces.output().delta_cmd(static_cast<Eigen::Index>(i));
      tm.delta_cmd_stamp_ns(flown_stamp_ns);
      truth.write(tm);
      msg::SimTick tick;
      stampHeader(tick.header(), msg::SIM_TICK_VERSION, simStampNs(t.t_s), t.step);
      tick.t_s(t.t_s);
      clock.write(tick);
      msg::SensorSample sm = toMsg(measureClean(t), t.step);
      clean_stamp_ns[static_cast<std::size_t>(t.step) % clean_stamp_ns.size()].store(
          static_cast<std::int64_t>(sm.header().stamp_ns()));
      last_clean_step.store(t.step);
      clean.write(sm);
      ctx.counters().steps++;  // a step is counted when its samples are out
    };
    // Ready when this node's endpoints are matched and every expected node reports READY.
    const auto setReady = [&] {
      const bool mine = clean.matchedReaders() > 0 && clock.matchedReaders() > 0 && command.matchedWriters() > 0 &&
                        (!recorded || truth.matchedReaders() > 0);
      ctx.counters().state = mine ? msg::NODE_READY : msg::NODE_STARTING;
      return gate.missing().empty() && (mine || !lockstep);
    };

    ctx.log->info("{} steps", n_steps);
    LoopOptions loop;
    loop.step_on_listener = true;
    const int rc = ctx.run(lockstep ? Drive::kInput : Drive::kTimer, [&](Event event) {
      if (!started) {
        if (!setReady()) return true;  // lockstep: --start-timeout bounds the wait
        started = true;
        ctx.counters().state = msg::NODE_RUNNING;
        ctx.log->info("node set ready: step 0");
        publishSample(plant.truth());
        return true;
      }
      const std::int64_t k = plant.truth().step;
      const Stamped<CommandIn>& c = command_box.read();
      if (lockstep && (c.count == 0 || c.value.step != k)) {
        if (event == Event::kDeadline) ctx.log->warn("waiting for the command of step {}", k);
        return true;  // --stall-timeout bounds the wait
      }
      // Lockstep: on sample time, as fcs_sim; realtime: sample-and-hold of the newest command, on the clock.
      const double now_s = lockstep ? plant.truth().t_s : ctx.monotonicS();
      const bool fresh = c.count != seen_command;
      seen_command = c.count;
      const SurfaceState before = surfaces.output().state;
      if (fresh) flown_stamp_ns = c.value.stamp_ns;
      const SurfaceFailsafeOutput& u = surfaces.step(now_s, fresh ? &c.value.value : nullptr);
      if (!u.rejection.ok()) ctx.reject(kTopicCommand, u.rejection, commandFieldName(u.rejection.field));
      if (u.state_changed) ctx.events().changed("surfaces", surfaceStateName(before), surfaceStateName(u.state), now_s);
      if (u.state != SurfaceState::kCommanded && c.count > 0) ctx.counters().stale_inputs++;
      plant.step(u.delta_cmd);
      if (lockstep && plant.truth().step >= n_steps) return false;
      publishSample(plant.truth());
      return true;
    }, loop);
    if (!lockstep) {
      ctx.log->info("chain latency sensor sample -> command at the plant: {}", chain_latency.summary());
      ctx.writeLatency("chain", chain_latency);
    }
    return rc;
  });
}
