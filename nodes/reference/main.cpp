// fcs_reference_node: fcs/clock -> the scenario's reference y_r(t) -> fcs/reference.
// Driven by the plant's clock in both modes, so references follow simulated time.
// A clock tick that fails validation is not used: the last reference is sent again.
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

int main(int argc, char** argv) {
  return runNode("fcs_reference_node", "attitude reference of the scenario", argc, argv, {}, [](NodeContext& ctx) {
    // The reference is relative to the trim of the actual plant, as in fcs_sim.
    const TrimResult trim = trimLevel(Airframe(ctx.config.plant.airframe, ctx.config.plant.scale),
                                      ctx.config.scenario.trim);
    LatestBox<AtStep<double>> tick_box;  // simulated time of each step
    ReferenceWriter reference(ctx.participant, kTopicReference);
    TickReader clock(ctx.participant, kTopicClock,
                     ctx.storeIn<msg::SimTick>(kTopicClock, tick_box, [](const msg::SimTick& m) {
                       return AtStep<double>{m.header().step(), m.t_s()};
                     }));
    double t_last = 0.0;
    Vec3 y_last = referenceAt(ctx.config.scenario, trim.alpha_rad, 0.0);
    return ctx.relay(
        tick_box, [&] { return clock.matchedWriters() > 0; },
        [&](const AtStep<double>& tick) {
          if (const Verdict v = checkTime(tick.value); v.ok()) {
            t_last = tick.value;
            y_last = referenceAt(ctx.config.scenario, trim.alpha_rad, tick.value);
          } else {
            ctx.reject(kTopicClock, v, timeFieldName(v.field));
            ctx.counters().stale_inputs++;
          }
          msg::AttitudeReference out = toReferenceMsg(y_last, t_last, tick.step);
          reference.write(out);
        });
  });
}
