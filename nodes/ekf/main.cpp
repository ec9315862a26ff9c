// fcs_ekf_node: fcs/sensors/measured -> Ekf -> fcs/estimate. Steps once per
// measurement, on its arrival.
#include "fcs/runtime/latest_box.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

int main(int argc, char** argv) {
  const std::string name = "fcs_ekf_node";
  CLI::App app{"fcs_ekf_node: EKF on [alpha beta p q r]"};
  NodeOptions options;
  addNodeOptions(app, options);
  if (const int rc = parseNodeCommandLine(app, argc, argv); rc >= 0) return rc;
  return guardedMain(name, [&] {
    const NodeSetup setup = loadNodeSetup(name, options);
    auto log = makeLogger(name, options);
    Ekf ekf(setup.config.ekf, setup.config.plant.airframe);
    Wakeup wakeup;
    installSignalHandlers(wakeup);
    LatestBox<SensorSample> measured_box;

    Participant participant(setup.dds);
    EstimateWriter estimate(participant, kTopicEstimate);
    SensorReader measured(participant, kTopicSensorsMeasured, [&](const msg::SensorSample& m) {
      measured_box.write(fromMsg(m), monotonicNs());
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
      health.counters().state = measured.matchedWriters() > 0 && estimate.matchedReaders() > 0 ? msg::NODE_READY
                                                                                               : msg::NODE_STARTING;
      const Stamped<SensorSample>& in = measured_box.read();
      if (in.count == seen) return true;
      seen = in.count;
      const std::int64_t k = in.value.step;
      msg::StateEstimate out = toMsg(ekf.step(in.value), in.value.t_s, k);
      estimate.write(out);
      health.counters().steps++;
      return !(setup.mode == RunMode::kLockstep && k >= last_step);
    });
    log->info("stopping after {} steps", health.counters().steps.load());
    return 0;
  });
}
