// fcs_echo TOPIC [--csv|--json] [--count N]: prints the samples of one fcs
// topic, like `ros2 topic echo`. Every field of the topic's IDL struct, named by the
// generated table (fcs/msg/fields.hpp: header.step, x[6]), as fcs_record names its columns.
// Default: one readable line per sample, name=value and unit; --csv: a header, then one row
// per sample, the very cells fcs_record writes (doubles shortest round trip); --json: one
// JSON object per line, keyed by the field names. Stops after N samples or on SIGINT/SIGTERM.
//
// The DDS listener only queues samples; printing happens on the executor
// thread, so a slow terminal never stalls the listener (and with it the
// RELIABLE writer's acknowledgements).
#include <csignal>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "fcs/runtime/field_csv.hpp"
#include "fcs/runtime/field_json.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

// ---- formatting: the fields of the generated table (fcs/msg/fields.hpp) ---------------

enum class Format { kText, kCsv, kJson };

/// A value for people: booleans true/false, enums by their IDL enumerator name, doubles
/// shortest round trip.
template <class T>
std::string readable(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_enum_v<T>) {
    const char* name = msg::enumeratorName(v);
    return name ? name : valueText(v);
  } else {
    return valueText(v);
  }
}

/// One sample as one line: CSV as fcs_record writes it; text "name=value unit, ..."; JSON
/// {"name":value,...} (field_json.hpp, as fcs_bridge's JSON channels send it).
template <class Msg>
std::string formatLine(const Msg& m, Format format) {
  if (format == Format::kJson) return toJsonText(m) + '\n';
  std::string line;
  if (format == Format::kCsv) {
    appendCsvRow(line, m);
    return line + '\n';
  }
  bool first = true;
  msg::visitFields(m, [&](const msg::fields::Field& f, const auto& value) {
    if (!first) line += ", ";
    line += std::string(f.name) + "=" + readable(value);
    if (*f.unit) line += std::string(" ") + f.unit;
    first = false;
  });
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
    std::fputs((csvHeader<Msg>() + '\n').c_str(), stdout);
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
          std::fputs(formatLine(m, o.format).c_str(), stdout);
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

using EchoFn = int (*)(NodeContext&, const EchoOptions&);

/// Every fcs topic (kTopicTable) with the echo of its type.
const std::map<std::string, EchoFn>& topicTable() {
  static const std::map<std::string, EchoFn> table = [] {
    std::map<std::string, EchoFn> t;
    for (const TopicInfo& topic : kTopicTable) {
      const bool known = msg::visitType(topic.type, [&](auto type) {
        using Info = decltype(type);
        t[topic.name] = &echo<typename Info::Type, typename Info::PubSubType>;
      });
      if (!known) throw std::logic_error(std::string("kTopicTable: no IDL struct ") + topic.type);
    }
    return t;
  }();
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
    auto* csv_flag = app.add_flag("--csv", csv, "CSV: a header line, then one row per sample (fcs_record's columns)");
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
