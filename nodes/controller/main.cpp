// fcs_controller_node: (fcs/estimate | fcs/sensors/measured) + fcs/reference
// -> ControllerSupervisor (DTIBS + failsafe modes) -> fcs/actuators/command
// (+ fcs/controller/status). EKF in: x1/x2 from the estimate; EKF out (--ekf
// out): from the raw measurement, the EKF still running for monitoring.
// Modes (failsafe.hpp): nominal; degraded on raw measurements when the
// estimate is stale or invalid; hold trim when the measurements are stale too.
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

/// A sample with its step index and sample time.
template <class T>
struct Timed {
  std::int64_t step = -1;
  double t_s = 0.0;
  T value{};
};

}  // namespace

int main(int argc, char** argv) {
  std::string ekf_feed;
  const auto options = [&](CLI::App& app) {
    app.add_option("--ekf", ekf_feed, "in: fed by the EKF; out: raw measurements (default: controller.yaml feed)")
        ->check(CLI::IsMember({"in", "out"}));
  };
  return runNode("fcs_controller_node", "DTIBS attitude controller", argc, argv, options, [&](NodeContext& ctx) {
    if (!ekf_feed.empty()) ctx.config.feed = ekf_feed == "in" ? ControllerFeed::kEkf : ControllerFeed::kRaw;
    const bool ekf_in = ctx.config.feed == ControllerFeed::kEkf;
    ControllerSupervisor supervisor(ctx.config.controller, ctx.config.plant.airframe, ekf_in,
                                    nominalTrimSurfaces(ctx.config), ctx.config.validation, ctx.config.failsafe);
    LatestBox<SensorSample> measured_box;
    LatestBox<Timed<EkfOutput>> estimate_box;
    LatestBox<Timed<Vec3>> reference_box;

    CommandWriter command(ctx.participant, kTopicCommand);
    StatusWriter status(ctx.participant, kTopicControllerStatus);
    // Realtime: wake on the driving input (the estimate with EKF in, the
    // measurement with EKF out or when degraded), with a watchdog step when it
    // is overdue. Lockstep: on every input, all three must be there for step k.
    const bool lockstep = ctx.lockstep();
    SensorReader measured(ctx.participant, kTopicSensorsMeasured,
                          ctx.storeIn<msg::SensorSample>(kTopicSensorsMeasured, measured_box,
                                                         [](const msg::SensorSample& m) { return fromMsg(m); }));
    EstimateReader estimate(ctx.participant, kTopicEstimate,
                            ctx.storeIn<msg::StateEstimate>(kTopicEstimate, estimate_box, [](const msg::StateEstimate& m) {
                              return Timed<EkfOutput>{m.header().step(), m.t_s(), fromMsg(m)};
                            }));
    ReferenceReader reference(
        ctx.participant, kTopicReference,
        ctx.storeIn<msg::AttitudeReference>(
            kTopicReference, reference_box,
            [](const msg::AttitudeReference& m) { return Timed<Vec3>{m.header().step(), m.t_s(), fromMsg(m)}; },
            lockstep));

    const double Ts = ctx.config.plant.Ts_s;
    const auto period_ns = static_cast<std::int64_t>(Ts * 1e9);
    std::int64_t next_step = 0;  // lockstep: the step to compute next
    std::uint64_t seen_m = 0, seen_e = 0, seen_r = 0;
    std::int64_t last_k = -1, last_step_ns = 0;
    const std::int64_t restart_steps = stepsWithin(ctx.config.validation.max_age_s, Ts);
    std::uint16_t isolation_before = 0;  // isolationCode of the last step
    ctx.waiting_for = [&] {
      return "measurement, estimate and reference of step " + std::to_string(next_step);
    };
    ctx.log->info("EKF {}", ekf_in ? "in" : "out");
    LoopOptions loop;
    loop.step_on_listener = true;
    return ctx.run(Drive::kInput, [&](Event event) {
      if (ctx.counters().steps == 0) {
        const bool ready =
            measured.matchedWriters() > 0 && estimate.matchedWriters() > 0 && reference.matchedWriters() > 0;
        ctx.counters().state = ready ? msg::NODE_READY : msg::NODE_STARTING;
      }
      const Stamped<SensorSample>& m = measured_box.read();
      const Stamped<Timed<EkfOutput>>& e = estimate_box.read();
      const Stamped<Timed<Vec3>>& r = reference_box.read();
      const bool new_m = m.count != seen_m, new_e = e.count != seen_e, new_r = r.count != seen_r;
      std::int64_t k = 0;
      double now_s = 0.0;
      if (lockstep) {
        // Step k needs measurement, reference and estimate k, the estimate even with EKF out:
        // the whole set advances in unison, so no node can fall behind and miss a sample.
        // A standby is paced by nobody: when it fell behind, it goes on from the step its inputs agree on.
        if (ctx.standby() && m.count > 0 && e.count > 0 && r.count > 0 && m.value.step == r.value.step &&
            m.value.step == e.value.step && m.value.step > next_step) {
          ctx.counters().stale_inputs += static_cast<std::uint64_t>(m.value.step - next_step);
          next_step = m.value.step;
        }
        const auto at = [&](std::uint64_t count, std::int64_t step) { return count > 0 && step == next_step; };
        if (!at(m.count, m.value.step) || !at(r.count, r.value.step) || !at(e.count, e.value.step)) return true;
        k = next_step++;
        now_s = static_cast<double>(k) * Ts;  // = the plant's t_k: the failsafes run on sample time
      } else {
        // The first step waits for every input, as in lockstep; from then on the failsafes take over.
        if (last_k < 0 && (m.count == 0 || r.count == 0 || (ekf_in && e.count == 0))) return true;
        const std::int64_t now_ns = monotonicNs();
        const ControllerMode mode_now = supervisor.output().mode;
        const bool driven_by_estimate =
            ekf_in && (mode_now == ControllerMode::kNominal || mode_now == ControllerMode::kDegradedSensor);
        // The driver drives a step of its own only (step_order.hpp): one that came after the
        // watchdog computed its step, or older, waits in its box for the next step; stepping
        // the incremental law twice for one period would double its increment.
        const std::int64_t driver_step = driven_by_estimate ? e.value.step : m.value.step;
        const StepArrival arrival = arrivalOf(driver_step, last_k, restart_steps);
        const bool driver = (driven_by_estimate ? new_e : new_m) && arrival != StepArrival::kComputed &&
                            arrival != StepArrival::kPassed;
        // A watchdog step when the driver is overdue: on the executor's watchdog (no input at
        // all for 1.5 periods, then once a period), or on another input once 1.5 periods passed.
        const bool overdue = event == Event::kDeadline || now_ns - last_step_ns >= period_ns + period_ns / 2;
        if (!driver && !overdue) return true;
        last_step_ns = now_ns;
        k = driver ? driver_step : last_k + 1;
        now_s = static_cast<double>(now_ns) * 1e-9;
      }
      last_k = k;
      SupervisorInput in;
      in.now_s = now_s;
      if (new_m) in.measurement = &m.value;
      if (new_e) {
        in.estimate = &e.value.value;
        in.estimate_t_s = e.value.t_s;
      }
      if (new_r) {
        in.reference = &r.value.value;
        in.reference_t_s = r.value.t_s;
      }
      seen_m = m.count;
      seen_e = e.count;
      seen_r = r.count;
      const ControllerMode before = supervisor.output().mode;
      const SupervisorOutput& out = supervisor.step(in);
      if (out.rejected > 0) {
        static const char* const kTopics[] = {kTopicSensorsMeasured, kTopicEstimate, kTopicReference};
        const int which = out.last_rejected_input;
        const char* field = which == 0   ? sensorFieldName(out.last_rejection.field)
                            : which == 1 ? estimateFieldName(out.last_rejection.field)
                                         : referenceFieldName(out.last_rejection.field);
        for (int i = 0; i < out.rejected; ++i) ctx.reject(kTopics[which], out.last_rejection, field);
      }
      if (out.mode_changed && ctx.counters().steps > 0)
        ctx.events().changed("controller mode", modeName(before), modeName(out.mode), now_s);
      // A step on a staleness failsafe (an isolated channel is the FDI's, counted by its code below).
      if (out.mode == ControllerMode::kDegradedRaw || out.mode == ControllerMode::kHoldTrim || out.reference_stale)
        ctx.counters().stale_inputs++;
      const std::uint16_t code = isolationCode(out.isolated, out.isolation_cause);
      if (code != isolation_before) {
        // Which channel and why: the event log per channel (static names), fcs/health's detail from the code.
        static const char* const kWhat[5] = {"EKF channel alpha", "EKF channel beta", "EKF channel p", "EKF channel q",
                                             "EKF channel r"};
        for (int i = 0; i < 5; ++i) {
          const unsigned was = isolation_before >> (3 * i) & 7u, is = code >> (3 * i) & 7u;
          if (was != is)
            ctx.events().changed(kWhat[i], was ? fdiTestName(static_cast<FdiTest>(was)) : "used",
                                 is ? fdiTestName(static_cast<FdiTest>(is)) : "used", now_s);
        }
        isolation_before = code;
        ctx.counters().isolation.store(code);
      }
      const auto mode = static_cast<msg::ControllerMode>(static_cast<std::uint8_t>(out.mode));
      const double t_sample = lockstep || new_m ? m.value.t_s : static_cast<double>(k) * Ts;
      msg::ActuatorCommand cmd = toCommandMsg(out.delta_cmd, mode, simStampNs(t_sample), k);
      command.write(cmd);
      msg::ControllerStatus st =
          toStatusMsg(supervisor.controller().output(), t_sample, k, mode, out.isolated, out.isolation_cause);
      status.write(st);
      ctx.counters().state = out.mode == ControllerMode::kNominal ? msg::NODE_RUNNING : msg::NODE_DEGRADED;
      ctx.counters().steps++;
      return !(lockstep && k >= ctx.lastStep());
    }, loop);
  });
}
