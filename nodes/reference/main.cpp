// fcs_reference_node: fcs/clock -> the scenario's reference y_r(t) -> fcs/reference.
// Driven by the plant's clock in both modes, so references follow simulated time.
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
    TickReader clock(ctx.participant, kTopicClock, ctx.storeIn<msg::SimTick>(tick_box, [](const msg::SimTick& m) {
      return AtStep<double>{m.header().step(), m.t_s()};
    }));
    return ctx.relay(
        tick_box, [&] { return clock.matchedWriters() > 0; },
        [&](const AtStep<double>& tick) {
          msg::AttitudeReference out =
              toReferenceMsg(referenceAt(ctx.config.scenario, trim.alpha_rad, tick.value), tick.value, tick.step);
          reference.write(out);
          return tick.step;
        });
  });
}
