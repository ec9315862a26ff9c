// fcs_controller_node: (fcs/estimate | fcs/sensors/measured) + fcs/reference
// -> DtibsController -> fcs/actuators/command (+ fcs/controller/status).
// EKF in: x1/x2 from the estimate; EKF out (--ekf out): from the raw
// measurement, the EKF still running for monitoring.
#include "fcs/runtime/latest_box.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

struct StepEstimate {
  std::int64_t step = -1;
  EkfOutput estimate;
};
struct StepReference {
  std::int64_t step = -1;
  Vec3 y_r = Vec3::Zero();
};

int main(int argc, char** argv) {
  const std::string name = "fcs_controller_node";
  CLI::App app{"fcs_controller_node: DTIBS attitude controller"};
  NodeOptions options;
  addNodeOptions(app, options);
  std::string ekf_feed;
  app.add_option("--ekf", ekf_feed, "in: fed by the EKF; out: raw measurements (default: controller.yaml feed)")
      ->check(CLI::IsMember({"in", "out"}));
  if (const int rc = parseNodeCommandLine(app, argc, argv); rc >= 0) return rc;
  return guardedMain(name, [&] {
    NodeSetup setup = loadNodeSetup(name, options);
    if (!ekf_feed.empty()) setup.config.feed = ekf_feed == "in" ? ControllerFeed::kEkf : ControllerFeed::kRaw;
    const bool ekf_in = setup.config.feed == ControllerFeed::kEkf;
    auto log = makeLogger(name, options);
    DtibsController controller(setup.config.controller, setup.config.plant.airframe);
    Wakeup wakeup;
    installSignalHandlers(wakeup);
    LatestBox<SensorSample> measured_box;
    LatestBox<StepEstimate> estimate_box;
    LatestBox<StepReference> reference_box;

    Participant participant(setup.dds);
    CommandWriter command(participant, kTopicCommand);
    StatusWriter status(participant, kTopicControllerStatus);
    // Wake on the driving input only: the estimate (EKF in) or the measurement (EKF out);
    // in lockstep on every input, since all three must be there for step k.
    const bool lockstep = setup.mode == RunMode::kLockstep;
    SensorReader measured(participant, kTopicSensorsMeasured, [&](const msg::SensorSample& m) {
      measured_box.write(fromMsg(m), monotonicNs());
      if (lockstep || !ekf_in) wakeup.notify();
    });
    EstimateReader estimate(participant, kTopicEstimate, [&](const msg::StateEstimate& m) {
      estimate_box.write({m.header().step(), fromMsg(m)}, monotonicNs());
      if (lockstep || ekf_in) wakeup.notify();
    });
    ReferenceReader reference(participant, kTopicReference, [&](const msg::AttitudeReference& m) {
      reference_box.write({m.header().step(), fromMsg(m)}, monotonicNs());
      if (lockstep) wakeup.notify();
    });
    Executor executor({setup.mode, Drive::kInput, setup.config.plant.Ts_s}, wakeup, stopFlag());
    HealthReporter health(participant, name, executor.stats());

    const std::int64_t last_step = scenarioSteps(setup.config) - 1;
    const RunTimer timer(options);
    std::int64_t next_step = 0;        // lockstep: the step to compute next
    std::uint64_t seen_driver = 0;     // realtime: samples of the driving input consumed
    log->info("up: domain {}, {} mode, EKF {}", setup.dds.domain, options.mode, ekf_in ? "in" : "out");
    executor.run([&](Event) {
      if (timer.expired()) return false;
      const bool ready = measured.matchedWriters() > 0 && estimate.matchedWriters() > 0 &&
                         reference.matchedWriters() > 0 && command.matchedReaders() > 0;
      health.counters().state = ready ? msg::NODE_READY : msg::NODE_STARTING;
      const Stamped<SensorSample>& m = measured_box.read();
      const Stamped<StepEstimate>& e = estimate_box.read();
      const Stamped<StepReference>& r = reference_box.read();
      std::int64_t k = 0;
      if (lockstep) {
        if (m.count == 0 || m.value.step != next_step || r.count == 0 || r.value.step != next_step) return true;
        if (ekf_in && (e.count == 0 || e.value.step != next_step)) return true;
        k = next_step++;
      } else {
        const std::uint64_t driver = ekf_in ? e.count : m.count;
        if (driver == seen_driver || m.count == 0 || r.count == 0 || (ekf_in && e.count == 0)) return true;
        seen_driver = driver;
        k = m.value.step;
      }
      const DtibsOutput& out = controller.step(controllerInput(m.value, e.value.estimate, setup.config.feed, r.value.y_r));
      msg::ActuatorCommand cmd = toCommandMsg(out.delta_cmd, msg::MODE_NOMINAL, k);
      command.write(cmd);
      msg::ControllerStatus st = toStatusMsg(out, m.value.t_s, k, msg::MODE_NOMINAL);
      status.write(st);
      health.counters().steps++;
      return !(lockstep && k >= last_step);
    });
    log->info("stopping after {} steps", health.counters().steps.load());
    return 0;
  });
}
