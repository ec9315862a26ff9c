// fcs_reference_node: fcs/clock -> the scenario's reference y_r(t) -> fcs/reference.
// Driven by the plant's clock in both modes, so references follow simulated time.
#include "fcs/runtime/latest_box.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

struct Tick {
  std::int64_t step = 0;
  double t_s = 0.0;
};

int main(int argc, char** argv) {
  const std::string name = "fcs_reference_node";
  CLI::App app{"fcs_reference_node: attitude reference of the scenario"};
  NodeOptions options;
  addNodeOptions(app, options);
  if (const int rc = parseNodeCommandLine(app, argc, argv); rc >= 0) return rc;
  return guardedMain(name, [&] {
    const NodeSetup setup = loadNodeSetup(name, options);
    auto log = makeLogger(name, options);
    // The reference is relative to the trim of the actual plant, as in fcs_sim.
    const TrimResult trim = trimLevel(Airframe(setup.config.plant.airframe, setup.config.plant.scale),
                                      setup.config.scenario.trim);
    Wakeup wakeup;
    installSignalHandlers(wakeup);
    LatestBox<Tick> tick_box;

    Participant participant(setup.dds);
    ReferenceWriter reference(participant, kTopicReference);
    TickReader clock(participant, kTopicClock, [&](const msg::SimTick& m) {
      tick_box.write({m.header().step(), m.t_s()}, monotonicNs());
      wakeup.notify();
    });
    Executor executor({setup.mode, Drive::kInput, setup.config.plant.Ts_s}, wakeup, stopFlag());
    HealthReporter health(participant, name, executor.stats());

    std::uint64_t seen = 0;
    const std::int64_t last_step = scenarioSteps(setup.config) - 1;
    const RunTimer timer(options);
    log->info("up: domain {}, {} mode", setup.dds.domain, options.mode);
    executor.run([&](Event) {
      if (timer.expired()) return false;
      health.counters().state = clock.matchedWriters() > 0 && reference.matchedReaders() > 0 ? msg::NODE_READY
                                                                                             : msg::NODE_STARTING;
      const Stamped<Tick>& in = tick_box.read();
      if (in.count == seen) return true;
      seen = in.count;
      msg::AttitudeReference out =
          toReferenceMsg(referenceAt(setup.config.scenario, trim.alpha_rad, in.value.t_s), in.value.t_s, in.value.step);
      reference.write(out);
      health.counters().steps++;
      return !(setup.mode == RunMode::kLockstep && in.value.step >= last_step);
    });
    log->info("stopping after {} steps", health.counters().steps.load());
    return 0;
  });
}
