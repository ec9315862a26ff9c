// fcs_noise_node: fcs/sensors/clean -> NoiseInjector (delay, noise, bias) -> fcs/sensors/measured.
// Steps once per clean sample, on its arrival.
#include "fcs/runtime/latest_box.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

int main(int argc, char** argv) {
  const std::string name = "fcs_noise_node";
  CLI::App app{"fcs_noise_node: sensor-noise (fault) injector"};
  NodeOptions options;
  addNodeOptions(app, options);
  if (const int rc = parseNodeCommandLine(app, argc, argv); rc >= 0) return rc;
  return guardedMain(name, [&] {
    const NodeSetup setup = loadNodeSetup(name, options);
    auto log = makeLogger(name, options);
    NoiseInjector noise(setup.config.noise);
    Wakeup wakeup;
    installSignalHandlers(wakeup);
    LatestBox<SensorSample> clean_box;

    Participant participant(setup.dds);
    SensorWriter measured(participant, kTopicSensorsMeasured);
    SensorReader clean(participant, kTopicSensorsClean, [&](const msg::SensorSample& m) {
      clean_box.write(fromMsg(m), monotonicNs());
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
      health.counters().state = clean.matchedWriters() > 0 && measured.matchedReaders() >= 2 ? msg::NODE_READY
                                                                                             : msg::NODE_STARTING;
      const Stamped<SensorSample>& in = clean_box.read();
      if (in.count == seen) return true;
      seen = in.count;
      const std::int64_t k = in.value.step;  // the clean sample is stamped with the plant's step
      msg::SensorSample out = toMsg(noise.step(in.value), k);
      measured.write(out);
      health.counters().steps++;
      return !(setup.mode == RunMode::kLockstep && k >= last_step);
    });
    log->info("stopping after {} steps", health.counters().steps.load());
    return 0;
  });
}
