// fcs_ekf_node: fcs/sensors/measured -> GuardedEkf -> fcs/estimate. Steps once
// per measurement, on its arrival; a rejected measurement (NaN, out of range)
// never reaches the filter, which predicts instead, as it does in realtime
// when a measurement is overdue by half a period (failsafe.hpp, ekf.hpp).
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
          if (!ekf.lastVerdict().ok())
            ctx.reject(kTopicSensorsMeasured, ekf.lastVerdict(), sensorFieldName(ekf.lastVerdict().field));
          t_last = s.t_s;
          publish(e, s.t_s, s.step);
        },
        [&](std::int64_t step) {  // realtime: the measurement is overdue
          t_last += ctx.config.plant.Ts_s;
          publish(ekf.step(nullptr), t_last, step);
        });
  });
}
