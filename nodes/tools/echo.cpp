// fcs_echo TOPIC [--csv|--json] [--count N]: prints the samples of one fcs
// topic, like `ros2 topic echo`. Default: one readable line per sample with
// field names and units; --csv: a header, then one row per sample (doubles at
// %.17g); --json: one JSON object per line. Stops after N samples or on SIGINT/SIGTERM.
//
// The DDS listener only queues samples; printing happens on the executor
// thread, so a slow terminal never stalls the listener (and with it the
// RELIABLE writer's acknowledgements).
#include <array>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

// ---- a sample as a flat list of named scalar fields ------------------------

struct Enum {
  int value;
  const char* label;
};
struct Field {
  std::string name;
  const char* unit;  // "" when dimensionless
  std::variant<double, std::int64_t, std::uint64_t, bool, std::string, Enum> value;
};
using Fields = std::vector<Field>;

template <class T>
void add(Fields& f, std::string name, const char* unit, T value) {
  f.push_back({std::move(name), unit, value});
}
/// An array member, one field per element: `prefix` + element name.
template <std::size_t N>
void addArray(Fields& f, const std::string& prefix, const std::array<double, N>& a,
              const std::array<const char*, N>& names, const std::array<const char*, N>& units) {
  for (std::size_t i = 0; i < N; ++i) add(f, prefix + names[i], units[i], a[i]);
}
template <std::size_t N>
void addArray(Fields& f, const std::string& prefix, const std::array<double, N>& a,
              const std::array<const char*, N>& names, const char* unit) {
  for (std::size_t i = 0; i < N; ++i) add(f, prefix + names[i], unit, a[i]);
}

constexpr std::array<const char*, 3> kSurfaces{"a", "e", "r"};  // aileron, elevator, rudder
constexpr std::array<const char*, 3> kAttitude{"phi", "alpha", "beta"};
constexpr std::array<const char*, 3> kRates{"p", "q", "r"};
constexpr std::array<const char*, 5> kEkfState{"alpha", "beta", "p", "q", "r"};
constexpr std::array<const char*, 5> kEkfUnits{"rad", "rad", "rad/s", "rad/s", "rad/s"};
constexpr std::array<const char*, 5> kEkfUnits2{"rad^2", "rad^2", "(rad/s)^2", "(rad/s)^2", "(rad/s)^2"};

const char* label(msg::ControllerMode m) {
  switch (m) {
    case msg::MODE_NOMINAL: return "NOMINAL";
    case msg::MODE_DEGRADED_RAW: return "DEGRADED_RAW";
    case msg::MODE_HOLD_TRIM: return "HOLD_TRIM";
  }
  return "?";
}
const char* label(msg::NodeState s) { return nodeStateName(s); }
template <class E>
Enum enumField(E e) {
  return {static_cast<int>(e), label(e)};
}

// One describe() per topic type; units and element names as in the IDL comments.
void describe(const msg::Header& h, Fields& f) {
  add(f, "version", "", static_cast<std::uint64_t>(h.version()));
  add(f, "stamp_ns", "ns", static_cast<std::uint64_t>(h.stamp_ns()));
  add(f, "sample_stamp_ns", "ns", static_cast<std::uint64_t>(h.sample_stamp_ns()));
  add(f, "seq", "", static_cast<std::uint64_t>(h.seq()));
  add(f, "step", "", static_cast<std::int64_t>(h.step()));
  add(f, "strength", "", static_cast<std::uint64_t>(h.strength()));
}
void describe(const msg::SimTick& m, Fields& f) {
  describe(m.header(), f);
  add(f, "t_s", "s", m.t_s());
}
void describe(const msg::PlantTruth& m, Fields& f) {
  describe(m.header(), f);
  add(f, "t_s", "s", m.t_s());
  addArray<12>(f, "", m.x(), {"pn", "pe", "pd", "u", "v", "w", "phi", "theta", "psi", "p", "q", "r"},
               {"m", "m", "m", "m/s", "m/s", "m/s", "rad", "rad", "rad", "rad/s", "rad/s", "rad/s"});
  addArray(f, "servo_rad_", m.servo_rad(), kSurfaces, "rad");
  addArray(f, "servo_rate_radps_", m.servo_rate_radps(), kSurfaces, "rad/s");
  addArray(f, "surface_rad_", m.surface_rad(), kSurfaces, "rad");
  add(f, "V_mps", "m/s", m.V_mps());
  add(f, "alpha_rad", "rad", m.alpha_rad());
  add(f, "beta_rad", "rad", m.beta_rad());
  add(f, "thrust_N", "N", m.thrust_N());
  addArray(f, "delta_cmd_rad_", m.delta_cmd_rad(), kSurfaces, "rad");
  add(f, "delta_cmd_stamp_ns", "ns", static_cast<std::uint64_t>(m.delta_cmd_stamp_ns()));
}
void describe(const msg::SensorSample& m, Fields& f) {
  describe(m.header(), f);
  add(f, "t_s", "s", m.t_s());
  add(f, "alpha_rad", "rad", m.alpha_rad());
  add(f, "beta_rad", "rad", m.beta_rad());
  add(f, "p_radps", "rad/s", m.p_radps());
  add(f, "q_radps", "rad/s", m.q_radps());
  add(f, "r_radps", "rad/s", m.r_radps());
  add(f, "phi_rad", "rad", m.phi_rad());
  add(f, "theta_rad", "rad", m.theta_rad());
  add(f, "psi_rad", "rad", m.psi_rad());
  add(f, "V_mps", "m/s", m.V_mps());
  add(f, "h_m", "m", m.h_m());
  addArray(f, "servo_rad_", m.servo_rad(), kSurfaces, "rad");
  add(f, "thrust_N", "N", m.thrust_N());
}
void describe(const msg::StateEstimate& m, Fields& f) {
  describe(m.header(), f);
  add(f, "t_s", "s", m.t_s());
  addArray(f, "x_hat_", m.x_hat(), kEkfState, kEkfUnits);
  addArray(f, "P_diag_", m.P_diag(), kEkfState, kEkfUnits2);
  addArray(f, "innovation_", m.innovation(), kEkfState, kEkfUnits);
  add(f, "nis", "", m.nis());
  add(f, "valid", "", m.valid());
}
void describe(const msg::AttitudeReference& m, Fields& f) {
  describe(m.header(), f);
  add(f, "t_s", "s", m.t_s());
  add(f, "phi_rad", "rad", m.phi_rad());
  add(f, "alpha_rad", "rad", m.alpha_rad());
  add(f, "beta_rad", "rad", m.beta_rad());
}
void describe(const msg::ActuatorCommand& m, Fields& f) {
  describe(m.header(), f);
  addArray(f, "delta_cmd_rad_", m.delta_cmd_rad(), kSurfaces, "rad");
  add(f, "mode", "", enumField(m.mode()));
}
void describe(const msg::ControllerStatus& m, Fields& f) {
  describe(m.header(), f);
  add(f, "t_s", "s", m.t_s());
  addArray(f, "y_c_", m.y_c(), kAttitude, "rad");
  addArray(f, "ydot_c_", m.ydot_c(), kAttitude, "rad/s");
  addArray(f, "x2c_", m.x2c(), kRates, "rad/s");
  addArray(f, "z1_", m.z1(), kAttitude, "rad");
  addArray(f, "z2_", m.z2(), kRates, "rad/s");
  addArray(f, "zeta1_", m.zeta1(), kAttitude, "");
  addArray(f, "zeta2_", m.zeta2(), kRates, "");
  add(f, "saturated", "", static_cast<std::uint64_t>(m.saturated()));
  add(f, "mode", "", enumField(m.mode()));
}
void describe(const msg::NodeHealth& m, Fields& f) {
  describe(m.header(), f);
  add(f, "node", "", m.node().to_string());
  add(f, "state", "", enumField(m.state()));
  add(f, "steps", "", static_cast<std::uint64_t>(m.steps()));
  add(f, "overruns", "", static_cast<std::uint64_t>(m.overruns()));
  add(f, "stale_inputs", "", static_cast<std::uint64_t>(m.stale_inputs()));
  add(f, "rejected_samples", "", static_cast<std::uint64_t>(m.rejected_samples()));
  add(f, "foreign_samples", "", static_cast<std::uint64_t>(m.foreign_samples()));
  add(f, "period_mean_s", "s", m.period_mean_s());
  add(f, "lateness_max_s", "s", m.lateness_max_s());
}

// ---- formatting ------------------------------------------------------------

enum class Format { kText, kCsv, kJson };

/// Shortest text that reads back to the same double (exact, and short for people).
std::string shortest(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return {buf.data(), r.ptr};
}
std::string fixed17(double v) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.17g", v);
  return buf.data();
}
std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      std::array<char, 8> buf{};
      std::snprintf(buf.data(), buf.size(), "\\u%04x", static_cast<unsigned>(c));
      out += buf.data();
    } else {
      out += c;
    }
  }
  return out + "\"";
}
std::string csvString(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string valueText(const Field& field, Format format) {
  return std::visit(
      [format](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          if (format == Format::kCsv) return fixed17(v);
          if (format == Format::kJson && !std::isfinite(v)) return "null";  // JSON has no NaN/Inf
          return shortest(v);
        } else if constexpr (std::is_same_v<T, bool>) {
          if (format == Format::kCsv) return v ? "1" : "0";
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return format == Format::kJson ? jsonString(v) : format == Format::kCsv ? csvString(v) : v;
        } else if constexpr (std::is_same_v<T, Enum>) {
          // CSV keeps the number (as fcs_record does); people and JSON get the name.
          if (format == Format::kCsv) return std::to_string(v.value);
          return format == Format::kJson ? jsonString(v.label) : v.label;
        } else {
          return std::to_string(v);
        }
      },
      field.value);
}

std::string formatLine(const Fields& fields, Format format) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const Field& f = fields[i];
    if (format == Format::kCsv) {
      if (i) line += ',';
      line += valueText(f, format);
    } else if (format == Format::kJson) {
      line += i ? "," : "{";
      line += jsonString(f.name) + ":" + valueText(f, format);
    } else {
      if (i) line += ", ";
      line += f.name + "=" + valueText(f, format);
      if (*f.unit) line += std::string(" ") + f.unit;
    }
  }
  if (format == Format::kJson) line += '}';
  return line + '\n';
}

// ---- listener -> executor hand-off -----------------------------------------

/// Samples handed from the DDS listener to the executor. Holds at most
/// `capacity`; with a sample limit, it accepts exactly the first `limit`
/// samples (capacity = limit, so none is lost); without one, a full queue drops
/// its oldest sample and counts it.
template <class Msg>
class SampleQueue {
 public:
  SampleQueue(std::size_t capacity, std::uint64_t limit) : capacity_(capacity), limit_(limit) {}
  void push(const Msg& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (limit_ && accepted_ >= limit_) return;
    ++accepted_;
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(m);
  }
  std::deque<Msg> takeAll() {
    std::deque<Msg> out;
    std::lock_guard<std::mutex> lock(mutex_);
    out.swap(queue_);
    return out;
  }
  std::uint64_t dropped() {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

 private:
  std::mutex mutex_;
  std::deque<Msg> queue_;
  const std::size_t capacity_;
  const std::uint64_t limit_;
  std::uint64_t accepted_ = 0, dropped_ = 0;
};

/// The health reports of this process itself are not echoed (it publishes
/// fcs/health like every node, but a monitor should not watch itself).
template <class Msg>
bool ownSample(const Msg&, const std::string&) {
  return false;
}
bool ownSample(const msg::NodeHealth& m, const std::string& self) { return m.node().to_string() == self; }

struct EchoOptions {
  std::string topic;
  Format format = Format::kText;
  std::uint64_t count = 0;  // 0: until signalled
};

template <class Msg, class PubSubType>
int echo(NodeContext& ctx, const EchoOptions& o) {
  constexpr std::size_t kUnlimitedCapacity = 4096;  // ~20 s of a 200 Hz topic behind the terminal
  SampleQueue<Msg> queue(o.count ? static_cast<std::size_t>(o.count) : kUnlimitedCapacity, o.count);
  if (o.format == Format::kCsv) {
    Fields names;
    describe(Msg{}, names);
    std::string header;
    for (const Field& f : names) header += (header.empty() ? "" : ",") + f.name;
    std::fputs((header + '\n').c_str(), stdout);
    std::fflush(stdout);
  }
  // VOLATILE in both modes: a monitor shows live samples, not the writers' history.
  Reader<Msg, PubSubType> reader(
      ctx.participant, o.topic,
      [&](const Msg& m) {
        if (ownSample(m, ctx.name)) return;
        queue.push(m);
        ctx.wakeup.notify();
      },
      "fcs_state_reader");
  std::uint64_t printed = 0;
  bool output_ok = true;
  LoopOptions loop;
  loop.lockstep_wait_s = 0.1;
  loop.stall_watchdog = false;  // a monitor waits for samples as long as it is asked to
  loop.signal_ends_run = true;
  const int rc = ctx.run(
      Drive::kInput,
      [&](Event) {
        ctx.counters().state = msg::NODE_RUNNING;
        const std::deque<Msg> batch = queue.takeAll();
        for (const Msg& m : batch) {
          Fields fields;
          describe(m, fields);
          std::fputs(formatLine(fields, o.format).c_str(), stdout);
          ++printed;
          ctx.counters().steps++;
        }
        // A closed pipe (`fcs_echo ... | head`) ends the run instead of killing the process.
        if (!batch.empty() && std::fflush(stdout) != 0) output_ok = false;
        return output_ok && !(o.count && printed >= o.count);
      },
      loop);
  if (const std::uint64_t d = queue.dropped()) ctx.log->warn("{} samples dropped: output too slow", d);
  return output_ok ? rc : 1;
}

/// The nine fcs topics of DESIGN.md and their types.
const std::map<std::string, int (*)(NodeContext&, const EchoOptions&)>& topicTable() {
  static const std::map<std::string, int (*)(NodeContext&, const EchoOptions&)> table{
      {kTopicClock, &echo<msg::SimTick, msg::SimTickPubSubType>},
      {kTopicTruth, &echo<msg::PlantTruth, msg::PlantTruthPubSubType>},
      {kTopicSensorsClean, &echo<msg::SensorSample, msg::SensorSamplePubSubType>},
      {kTopicSensorsMeasured, &echo<msg::SensorSample, msg::SensorSamplePubSubType>},
      {kTopicEstimate, &echo<msg::StateEstimate, msg::StateEstimatePubSubType>},
      {kTopicReference, &echo<msg::AttitudeReference, msg::AttitudeReferencePubSubType>},
      {kTopicCommand, &echo<msg::ActuatorCommand, msg::ActuatorCommandPubSubType>},
      {kTopicControllerStatus, &echo<msg::ControllerStatus, msg::ControllerStatusPubSubType>},
      {kTopicHealth, &echo<msg::NodeHealth, msg::NodeHealthPubSubType>},
  };
  return table;
}

}  // namespace

int main(int argc, char** argv) {
  EchoOptions o;
  bool csv = false, json = false;
  const auto options = [&](CLI::App& app) {
    std::vector<std::string> known;
    for (const auto& entry : topicTable()) known.push_back(entry.first);
    // An unknown topic is a usage error (exit 2) whose message lists the known ones.
    app.add_option("topic", o.topic, "fcs topic to print")->required()->check(CLI::IsMember(known));
    auto* csv_flag = app.add_flag("--csv", csv, "CSV: a header line, then one row per sample (%.17g)");
    app.add_flag("--json", json, "one JSON object per line")->excludes(csv_flag);
    app.add_option("--count", o.count, "stop after this many samples (0: until SIGINT/SIGTERM)");
  };
  // Output errors (closed pipe) are handled where stdout is flushed.
  std::signal(SIGPIPE, SIG_IGN);
  return runNode("fcs_echo", "print the samples of one fcs topic", argc, argv, options, [&](NodeContext& ctx) {
    o.format = csv ? Format::kCsv : json ? Format::kJson : Format::kText;
    return topicTable().at(o.topic)(ctx, o);
  });
}
