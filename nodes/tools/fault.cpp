// fcs_fault: switches the noise injector's fault modes while it runs, through
// fcs/noise/faults (the same faults as noise.yaml "faults", sensor_faults.hpp).
//   fcs_fault set --slot 0 --kind dropout --channels alpha,beta --for 2 --probability 0.3 --burst 5
//   fcs_fault set --slot 1 --kind stuck --channels q --start 1 --for 3
//   fcs_fault clear --slot 0        fcs_fault clear-all
// Times count from the first sample after the command arrives (--absolute: sample
// time of the run). Magnitudes are in the channels' units as in noise.yaml: deg,
// deg/s, m/s, m. It waits for the noise node to subscribe (--wait; --readers N when
// monitors such as fcs_echo must hear the command too: the first reader to match is
// often not the last), writes once, waits for the acknowledgement, and exits 0; 1 when
// fewer readers listened; 2 on bad arguments (nothing sent).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <thread>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

const std::vector<std::string> kChannels = {"alpha", "beta", "p",       "q",       "r",      "phi",   "theta",
                                            "psi",   "V",    "h",       "servo_a", "servo_e", "servo_r"};
const std::vector<std::string> kKinds = {"dropout", "stuck", "spike", "delay", "bias", "drift", "noise"};

using FaultCommandWriter = Writer<msg::FaultCommand, msg::FaultCommandPubSubType>;

struct Args {
  std::string action;
  int slot = 0;
  std::string kind = "dropout", channels;
  double start_s = 0.0, for_s = std::numeric_limits<double>::infinity();
  bool absolute = false;
  double probability = 1.0, magnitude = 0.0;
  int burst = 1, delay = 1;
  double wait_s = 5.0;
  int readers = 1;
};

/// The fault of `set`, or a usage error naming the option and what is allowed.
SensorFault faultOf(const Args& a) {
  SensorFault f;
  f.kind = static_cast<FaultKind>(std::find(kKinds.begin(), kKinds.end(), a.kind) - kKinds.begin());
  bool si = false, degrees = false;
  std::stringstream ss(a.channels);
  for (std::string c; std::getline(ss, c, ',');) {
    const auto it = std::find(kChannels.begin(), kChannels.end(), c);
    if (it == kChannels.end())
      throw CLI::ValidationError("--channels", "unknown channel '" + c + "'; allowed: alpha beta p q r phi theta psi V h servo_a servo_e servo_r");
    const int i = static_cast<int>(it - kChannels.begin());
    f.channels |= 1u << i;
    (i == ch::kV || i == ch::kH ? si : degrees) = true;
  }
  if (f.channels == 0) throw CLI::ValidationError("--channels", "at least one channel (comma-separated)");
  if (si && degrees && (f.kind == FaultKind::kSpike || f.kind == FaultKind::kBias ||
                          f.kind == FaultKind::kDrift || f.kind == FaultKind::kNoise))
    throw CLI::ValidationError("--magnitude", "the channels of one fault must share a unit: angles/rates or V/h");
  f.start_s = a.start_s;
  f.end_s = a.start_s + a.for_s;
  f.probability = a.probability;
  f.burst_samples = a.burst;
  f.magnitude = degrees ? deg2rad(a.magnitude) : a.magnitude;
  f.delay_samples = a.delay;
  if (const char* why = faultProblem(f, ch::kCount, NoiseInjector::kMaxDelay))
    throw CLI::ValidationError("fault", why);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  const auto options = [&](CLI::App& app) {
    app.add_option("action", a.action, "set, clear or clear-all")->required()->check(CLI::IsMember({"set", "clear", "clear-all"}));
    app.add_option("--slot", a.slot, "fault slot 0..7")->check(CLI::Range(0, FaultTable::kSlots - 1));
    app.add_option("--kind", a.kind, "dropout, stuck, spike, delay, bias, drift (magnitude per s) or noise (magnitude: added std)")->check(CLI::IsMember(kKinds));
    app.add_option("--channels", a.channels, "comma-separated: alpha beta p q r phi theta psi V h servo_a servo_e servo_r");
    app.add_option("--start", a.start_s, "start, s after the command (sample time with --absolute)")->check(CLI::Range(0.0, 86400.0));
    app.add_option("--for", a.for_s, "duration, s (default: until cleared)")->check(CLI::PositiveNumber);
    app.add_flag("--absolute", a.absolute, "--start is sample time of the run, not relative to now");
    app.add_option("--probability", a.probability, "dropout: a burst starts; spike: per sample; 0..1")->check(CLI::Range(0.0, 1.0));
    app.add_option("--burst", a.burst, "dropout: samples lost per burst")->check(CLI::Range(1, 100000));
    app.add_option("--magnitude", a.magnitude, "spike amplitude / bias step (deg, deg/s, m/s, m)");
    app.add_option("--delay", a.delay, "delay: extra samples (1..64 minus the noise delay)")->check(CLI::Range(1, 64));
    app.add_option("--wait", a.wait_s, "wait this long for the noise node to subscribe, s")->check(CLI::Range(0.1, 600.0));
    app.add_option("--readers", a.readers, "send once this many readers subscribed (the noise node and any monitors)")
        ->check(CLI::Range(1, 1000));
  };
  return runNode("fcs_fault", "switch the noise injector's fault modes", argc, argv, options, [&](NodeContext& ctx) {
    msg::FaultCommand cmd;
    stampHeader(cmd.header(), msg::FAULT_COMMAND_VERSION, realtimeNs(), 0);
    cmd.slot(static_cast<std::uint16_t>(a.slot));
    if (a.action == "set") {
      SensorFault f;
      try {
        f = faultOf(a);
      } catch (const CLI::ValidationError& e) {
        std::fprintf(stderr, "fcs_fault: %s (nothing sent)\n", e.what());
        return 2;
      }
      cmd.action(msg::FAULT_SET);
      cmd.fault(toMsg(f, !a.absolute));
    } else {
      cmd.action(a.action == "clear" ? msg::FAULT_CLEAR : msg::FAULT_CLEAR_ALL);
    }
    FaultCommandWriter writer(ctx.participant, kTopicNoiseFaults);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.wait_s);
    while (writer.matchedReaders() < a.readers && std::chrono::steady_clock::now() < until && !stopFlag().load())
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (writer.matchedReaders() < a.readers) {
      std::fprintf(stderr, "fcs_fault: %d of the %d readers wanted subscribed to %s within %.1f s (nothing sent)\n",
                   writer.matchedReaders(), a.readers, kTopicNoiseFaults, a.wait_s);
      return 1;
    }
    writer.write(cmd);
    if (!ctx.participant.flush(a.wait_s)) {
      std::fprintf(stderr, "fcs_fault: the command was not acknowledged within %.1f s\n", a.wait_s);
      return 1;
    }
    ctx.log->info("{} slot {} sent to {} reader(s)", a.action, a.slot, writer.matchedReaders());
    return 0;
  });
}
