// fcs_noise_node: fcs/sensors/clean -> NoiseInjector (delay, noise, bias, fault
// modes) -> fcs/sensors/measured. Steps once per clean sample, on its arrival.
// fcs/noise/faults (fcs_fault) switches the fault modes while running.
#include <limits>

#include "fcs/runtime/mailbox.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

/// A fault command, checked, waiting for the executor.
struct FaultOrder {
  msg::FaultAction action = msg::FAULT_CLEAR_ALL;
  int slot = 0;
  SensorFault fault;
  bool relative = false;
};

const char* slotName(int slot) {
  static const char* const names[FaultTable::kSlots] = {"fault slot 0", "fault slot 1", "fault slot 2",
                                                       "fault slot 3", "fault slot 4", "fault slot 5",
                                                       "fault slot 6", "fault slot 7"};
  return slot >= 0 && slot < FaultTable::kSlots ? names[slot] : "fault slot ?";
}

}  // namespace

int main(int argc, char** argv) {
  return runNode("fcs_noise_node", "sensor-noise (fault) injector", argc, argv, {}, [](NodeContext& ctx) {
    NoiseInjector noise(ctx.config.noise);
    LatestBox<SensorSample> clean_box;
    Mailbox<FaultOrder, 16> orders;
    SensorWriter measured(ctx.participant, kTopicSensorsMeasured);
    SensorReader clean(ctx.participant, kTopicSensorsClean,
                       ctx.storeIn<msg::SensorSample>(kTopicSensorsClean, clean_box,
                                                      [](const msg::SensorSample& m) { return fromMsg(m); }));
    // Commands are checked here, on the listener thread: the executor only applies them.
    FaultCommandReader faults(ctx.participant, kTopicNoiseFaults, [&](const msg::FaultCommand& m) {
      FaultOrder o{m.action(), m.slot(), fromMsg(m.fault()), m.fault().relative()};
      const char* why = m.action() > msg::FAULT_CLEAR_ALL      ? "action: allowed set, clear, clear_all"
                        : o.slot >= FaultTable::kSlots         ? "slot: allowed 0..7"
                        : m.action() == msg::FAULT_SET         ? faultProblem(o.fault, ch::kCount, noise.maxFaultDelay())
                                                               : nullptr;
      if (why) ctx.log->warn("{}: fault command refused: {}", kTopicNoiseFaults, why);
      else if (!orders.post(o)) ctx.log->warn("{}: fault command dropped: 16 waiting already", kTopicNoiseFaults);
    });
    const auto applyOrders = [&](double t_s) {
      orders.drain([&](FaultOrder& o) {
        if (o.action == msg::FAULT_CLEAR_ALL) {
          noise.faults().clearAll();
          ctx.events().changed("fault table", "as it was", "cleared", t_s);
        } else if (o.action == msg::FAULT_CLEAR) {
          noise.faults().set(o.slot, nullptr);
          ctx.events().changed(slotName(o.slot), "as it was", "off", t_s);
        } else {
          if (o.relative) {  // from the first sample after the command
            o.fault.start_s += t_s;
            o.fault.end_s += t_s;
          }
          noise.faults().set(o.slot, &o.fault);
          ctx.events().changed(slotName(o.slot), "as it was", faultKindName(o.fault.kind), t_s);
        }
      });
    };
    // A sample that is not there travels as NaN in lockstep (the set must go on), and not at all in realtime.
    const auto missing = [](const SensorSample& s) {
      SensorSample m = s;
      m.y.setConstant(std::numeric_limits<double>::quiet_NaN());
      return m;
    };
    return ctx.relay(
        clean_box, [&] { return clean.matchedWriters() > 0; },
        [&](const SensorSample& s) {
          applyOrders(s.t_s);
          const Verdict v = checkSensor(s, ctx.config.validation);
          SensorSample out;
          if (v.ok()) {
            out = noise.step(s);
          } else {
            ctx.reject(kTopicSensorsClean, v, sensorFieldName(v.field));
            out = missing(s);
          }
          if (!ctx.lockstep() && out.y.array().isNaN().all()) return;  // a lost sample is not sent
          // The clean sample carries the plant's step; the output keeps it as its delivery step.
          msg::SensorSample m = toMsg(out, s.step);
          measured.write(m);
        });
  });
}
