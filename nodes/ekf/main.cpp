// fcs_ekf_node: fcs/sensors/measured -> GuardedEkf -> fcs/estimate. Steps once
// per measurement, on its arrival; a rejected measurement (NaN, out of range)
// never reaches the filter, which predicts instead, as it does in realtime
// when a measurement is overdue by half a period (failsafe.hpp, ekf.hpp). A
// measurement that comes after its step was predicted updates that prediction
// (published again for the same step, updated); an older one is rejected.
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

int main(int argc, char** argv) {
  return runNode("fcs_ekf_node", "EKF on [alpha beta p q r]", argc, argv, {}, [](NodeContext& ctx) {
    GuardedEkf ekf(ctx.config.ekf, ctx.config.plant.airframe, ctx.config.validation, ctx.config.failsafe.fdi);
    LatestBox<SensorSample> measured_box;
    EstimateWriter estimate(ctx.participant, kTopicEstimate);
    SensorReader measured(ctx.participant, kTopicSensorsMeasured,
                          ctx.storeIn<msg::SensorSample>(kTopicSensorsMeasured, measured_box,
                                                         [](const msg::SensorSample& m) { return fromMsg(m); }));
    bool was_valid = false;
    double t_last = 0.0;
    const auto publish = [&](const EkfOutput& e, double t_s, std::int64_t step) {
      if (!e.updated) ctx.counters().stale_inputs++;
      if (e.outlier) ctx.reject(kTopicSensorsMeasured, {Rejection::kOutlier, -1}, "x_F");
      if (e.valid != was_valid)
        ctx.events().changed("estimate", was_valid ? "valid" : "invalid",
                             e.valid ? "valid" : "invalid (no measurement for max_predict_s)", t_s);
      was_valid = e.valid;
      ctx.counters().state = e.updated ? msg::NODE_RUNNING : msg::NODE_DEGRADED;
      msg::StateEstimate out = toMsg(e, t_s, step);
      estimate.write(out);
    };
    return ctx.relay(
        measured_box, [&] { return measured.matchedWriters() > 0; },
        [&](const SensorSample& s) {
          const EkfOutput& e = ekf.step(&s);
          const Verdict& v = ekf.lastVerdict();
          if (!v.ok()) ctx.reject(kTopicSensorsMeasured, v, sensorFieldName(v.field));
          const StepArrival a = ekf.lastArrival();
          if (a == StepArrival::kPassed || (a == StepArrival::kComputed && !v.ok())) return;  // nothing new
          t_last = s.t_s;
          publish(e, s.t_s, ekf.estimateStep());
        },
        [&] {  // realtime: the measurement is overdue
          t_last += ctx.config.plant.Ts_s;
          const EkfOutput& e = ekf.step(nullptr);
          publish(e, t_last, ekf.estimateStep());
        });
  });
}
