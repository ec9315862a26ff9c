// fcs_controller_node: (fcs/estimate | fcs/sensors/measured) + fcs/reference
// -> DtibsController -> fcs/actuators/command (+ fcs/controller/status).
// EKF in: x1/x2 from the estimate; EKF out (--ekf out): from the raw
// measurement, the EKF still running for monitoring.
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

int main(int argc, char** argv) {
  std::string ekf_feed;
  const auto options = [&](CLI::App& app) {
    app.add_option("--ekf", ekf_feed, "in: fed by the EKF; out: raw measurements (default: controller.yaml feed)")
        ->check(CLI::IsMember({"in", "out"}));
  };
  return runNode("fcs_controller_node", "DTIBS attitude controller", argc, argv, options, [&](NodeContext& ctx) {
    if (!ekf_feed.empty()) ctx.config.feed = ekf_feed == "in" ? ControllerFeed::kEkf : ControllerFeed::kRaw;
    const bool ekf_in = ctx.config.feed == ControllerFeed::kEkf;
    DtibsController controller(ctx.config.controller, ctx.config.plant.airframe);
    LatestBox<SensorSample> measured_box;
    LatestBox<AtStep<EkfOutput>> estimate_box;
    LatestBox<AtStep<Vec3>> reference_box;

    CommandWriter command(ctx.participant, kTopicCommand);
    StatusWriter status(ctx.participant, kTopicControllerStatus);
    // Realtime: wake on the driving input only (the estimate with EKF in, the
    // measurement with EKF out). Lockstep: on every input, all three must be there for step k.
    const bool lockstep = ctx.lockstep();
    SensorReader measured(ctx.participant, kTopicSensorsMeasured,
                          ctx.storeIn<msg::SensorSample>(
                              measured_box, [](const msg::SensorSample& m) { return fromMsg(m); }, lockstep || !ekf_in));
    EstimateReader estimate(ctx.participant, kTopicEstimate,
                            ctx.storeIn<msg::StateEstimate>(
                                estimate_box,
                                [](const msg::StateEstimate& m) { return AtStep<EkfOutput>{m.header().step(), fromMsg(m)}; },
                                lockstep || ekf_in));
    ReferenceReader reference(ctx.participant, kTopicReference,
                              ctx.storeIn<msg::AttitudeReference>(
                                  reference_box,
                                  [](const msg::AttitudeReference& m) { return AtStep<Vec3>{m.header().step(), fromMsg(m)}; },
                                  lockstep));

    std::int64_t next_step = 0;     // lockstep: the step to compute next
    std::uint64_t seen_driver = 0;  // realtime: samples of the driving input consumed
    ctx.waiting_for = [&] {
      return "measurement, estimate and reference of step " + std::to_string(next_step);
    };
    ctx.log->info("EKF {}", ekf_in ? "in" : "out");
    return ctx.run(Drive::kInput, [&](Event) {
      if (ctx.counters().steps == 0) {
        const bool ready =
            measured.matchedWriters() > 0 && estimate.matchedWriters() > 0 && reference.matchedWriters() > 0;
        ctx.counters().state = ready ? msg::NODE_READY : msg::NODE_STARTING;
      }
      const Stamped<SensorSample>& m = measured_box.read();
      const Stamped<AtStep<EkfOutput>>& e = estimate_box.read();
      const Stamped<AtStep<Vec3>>& r = reference_box.read();
      std::int64_t k = 0;
      if (lockstep) {
        // Step k needs measurement, reference and estimate k, the estimate even with EKF out:
        // the whole set advances in unison, so no node can fall behind and miss a sample.
        const auto at = [&](std::uint64_t count, std::int64_t step) { return count > 0 && step == next_step; };
        if (!at(m.count, m.value.step) || !at(r.count, r.value.step) || !at(e.count, e.value.step)) return true;
        k = next_step++;
      } else {
        const std::uint64_t driver = ekf_in ? e.count : m.count;
        if (driver == seen_driver || m.count == 0 || r.count == 0 || (ekf_in && e.count == 0)) return true;
        seen_driver = driver;
        k = m.value.step;
        // Inputs held longer than two periods are used, but counted on fcs/health
        // (the failsafes that act on them come with the fault-tolerance work).
        const std::int64_t max_age_ns = static_cast<std::int64_t>(2e9 * ctx.config.plant.Ts_s);
        const std::int64_t now = monotonicNs();
        for (std::int64_t rx : {m.receive_ns, r.receive_ns, ekf_in ? e.receive_ns : now})
          if (now - rx > max_age_ns) ctx.counters().stale_inputs++;
      }
      const DtibsOutput& out =
          controller.step(controllerInput(m.value, e.value.value, ctx.config.feed, r.value.value));
      msg::ActuatorCommand cmd = toCommandMsg(out.delta_cmd, msg::MODE_NOMINAL, simStampNs(m.value.t_s), k);
      command.write(cmd);
      msg::ControllerStatus st = toStatusMsg(out, m.value.t_s, k, msg::MODE_NOMINAL);
      status.write(st);
      ctx.counters().state = msg::NODE_RUNNING;
      ctx.counters().steps++;
      return !(lockstep && k >= ctx.lastStep());
    });
  });
}
