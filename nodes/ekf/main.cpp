// fcs_ekf_node: fcs/sensors/measured -> Ekf -> fcs/estimate. Steps once per
// measurement, on its arrival.
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

int main(int argc, char** argv) {
  return runNode("fcs_ekf_node", "EKF on [alpha beta p q r]", argc, argv, {}, [](NodeContext& ctx) {
    Ekf ekf(ctx.config.ekf, ctx.config.plant.airframe);
    LatestBox<SensorSample> measured_box;
    EstimateWriter estimate(ctx.participant, kTopicEstimate);
    SensorReader measured(
        ctx.participant, kTopicSensorsMeasured,
        ctx.storeIn<msg::SensorSample>(measured_box, [](const msg::SensorSample& m) { return fromMsg(m); }));
    return ctx.relay(
        measured_box, [&] { return measured.matchedWriters() > 0; },
        [&](const SensorSample& s) {
          msg::StateEstimate out = toMsg(ekf.step(s), s.t_s, s.step);
          estimate.write(out);
          return s.step;
        });
  });
}
