// fcs_noise_node: fcs/sensors/clean -> NoiseInjector (delay, noise, bias) -> fcs/sensors/measured.
// Steps once per clean sample, on its arrival.
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

int main(int argc, char** argv) {
  return runNode("fcs_noise_node", "sensor-noise (fault) injector", argc, argv, {}, [](NodeContext& ctx) {
    NoiseInjector noise(ctx.config.noise);
    LatestBox<SensorSample> clean_box;
    SensorWriter measured(ctx.participant, kTopicSensorsMeasured);
    SensorReader clean(ctx.participant, kTopicSensorsClean,
                       ctx.storeIn<msg::SensorSample>(clean_box, [](const msg::SensorSample& m) { return fromMsg(m); }));
    return ctx.relay(
        clean_box, [&] { return clean.matchedWriters() > 0; },
        [&](const SensorSample& s) {
          // The clean sample carries the plant's step; the output keeps it as its delivery step.
          msg::SensorSample out = toMsg(noise.step(s), s.step);
          measured.write(out);
          return s.step;
        });
  });
}
