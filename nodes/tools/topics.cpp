// fcs_topics [--duration S] [--json] [--vehicle NAME|'*']: like `ros2 topic list` + `ros2 topic hz`.
// Subscribes to every fcs topic for S seconds (default 2), then prints one row
// per topic: name, type, publishers (most writers matched at once), samples received and
// the measured rate (--json: also first_s / last_s, when the first and the last sample came,
// in seconds after the window began; null when none came). With --vehicle '*' it watches every vehicle of the domain (a ground
// station, docs/fleets.md): one row per vehicle and topic, the vehicle told from each
// writer's participant (discovery), publishers the writers seen.
//
// It publishes nothing itself (no executor, hence no fcs/health report), so
// it never counts itself as a publisher of fcs/health.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

/// Arrival statistics of one topic (of one vehicle), updated from its listener thread.
class Arrivals {
 public:
  void record(std::int64_t now_ns, const WriterId& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (samples_++ == 0) first_ns_ = now_ns;
    last_ns_ = now_ns;
    writers_.insert(writer);
  }
  std::uint64_t samples() {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }
  int writers() {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<int>(writers_.size());
  }
  /// When the first and the last sample came, in seconds after start_ns (nullopt: none came).
  std::optional<std::pair<double, double>> spanAfter(std::int64_t start_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (samples_ == 0) return std::nullopt;
    return std::pair{static_cast<double>(first_ns_ - start_ns) * 1e-9, static_cast<double>(last_ns_ - start_ns) * 1e-9};
  }
  /// Mean rate over the intervals between the samples seen (0 with fewer than two).
  double rateHz() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (samples_ < 2 || last_ns_ <= first_ns_) return 0.0;
    return static_cast<double>(samples_ - 1) / (static_cast<double>(last_ns_ - first_ns_) * 1e-9);
  }

 private:
  std::mutex mutex_;
  std::uint64_t samples_ = 0;
  std::int64_t first_ns_ = 0, last_ns_ = 0;
  std::set<WriterId> writers_;
};

struct Probe {
  explicit Probe(Participant& p) : participant(p) {}
  virtual ~Probe() = default;
  virtual int matchedWriters() const = 0;
  /// Publishers: the most writers matched at once during the window, so a run
  /// that ends inside the window still shows who published.
  void sample() { publishers = std::max(publishers, matchedWriters()); }
  void record(const WriterId& w) {
    const std::int64_t now = monotonicNs();
    all.record(now, w);
    Arrivals* of_vehicle = nullptr;
    {
      const std::string vehicle = participant.peerOf(w).vehicle;
      std::lock_guard<std::mutex> lock(mutex);
      of_vehicle = &by_vehicle[vehicle];  // (std::map: the element stays where it is)
    }
    of_vehicle->record(now, w);
  }
  std::map<std::string, Arrivals*> vehicles() {
    std::lock_guard<std::mutex> lock(mutex);
    std::map<std::string, Arrivals*> out;
    for (auto& [v, a] : by_vehicle) out[v] = &a;
    return out;
  }
  Participant& participant;
  std::string topic, type;
  Arrivals all;
  int publishers = 0;
  std::mutex mutex;
  std::map<std::string, Arrivals> by_vehicle;
};

template <class Msg, class PubSubType>
struct ProbeOf : Probe {
  ProbeOf(Participant& p, const char* name)
      // VOLATILE: the measured rate is of live samples, not of a writer's history
      : Probe(p), reader(p, name, SampleSink<Msg>{[this](const Msg&, const WriterId& w) { record(w); }, {}},
                         "fcs_state_reader") {
    topic = name;
    type = PubSubType().getName();
  }
  int matchedWriters() const override { return reader.matchedWriters(); }
  Reader<Msg, PubSubType> reader;
};

template <class Msg, class PubSubType>
std::unique_ptr<Probe> probe(Participant& p, const char* name) {
  return std::make_unique<ProbeOf<Msg, PubSubType>>(p, name);
}

/// One row of the report: a topic, of one vehicle when every vehicle is watched.
struct Row {
  std::string vehicle, topic, type;
  int publishers;
  std::uint64_t samples;
  double rate_hz;
  std::optional<std::pair<double, double>> span_s;  ///< first and last sample, s after the window began
};

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  const auto options = [&](CLI::App& app) { app.add_flag("--json", json, "print one JSON document instead of a table"); };
  return runNode("fcs_topics", "list the fcs topics with publishers and rates", argc, argv, options, [&](NodeContext& ctx) {
    // --duration is the common node option (realtime run length); here it is the listening window.
    const double window_s = ctx.options.duration_s > 0.0 ? ctx.options.duration_s : 2.0;
    Participant& p = ctx.participant;
    // The window begins before the first reader exists, so no sample comes before it.
    const auto start = std::chrono::steady_clock::now();
    const std::int64_t start_ns = monotonicNs();
    std::vector<std::unique_ptr<Probe>> probes;
    probes.push_back(probe<msg::SimTick, msg::SimTickPubSubType>(p, kTopicClock));
    probes.push_back(probe<msg::PlantTruth, msg::PlantTruthPubSubType>(p, kTopicTruth));
    probes.push_back(probe<msg::SensorSample, msg::SensorSamplePubSubType>(p, kTopicSensorsClean));
    probes.push_back(probe<msg::SensorSample, msg::SensorSamplePubSubType>(p, kTopicSensorsMeasured));
    probes.push_back(probe<msg::StateEstimate, msg::StateEstimatePubSubType>(p, kTopicEstimate));
    probes.push_back(probe<msg::AttitudeReference, msg::AttitudeReferencePubSubType>(p, kTopicReference));
    probes.push_back(probe<msg::ActuatorCommand, msg::ActuatorCommandPubSubType>(p, kTopicCommand));
    probes.push_back(probe<msg::ControllerStatus, msg::ControllerStatusPubSubType>(p, kTopicControllerStatus));
    probes.push_back(probe<msg::NodeHealth, msg::NodeHealthPubSubType>(p, kTopicHealth));

    // Listen for the window; a signal ends it early (the handler wakes ctx.wakeup).
    const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(window_s));
    while (!stopFlag().load() && std::chrono::steady_clock::now() < end) {
      ctx.wakeup.waitUntil(std::min(end, std::chrono::steady_clock::now() + std::chrono::milliseconds(20)));
      for (const auto& pr : probes) pr->sample();
    }
    const double listened_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const bool every_vehicle = ctx.options.vehicle == kEveryVehicle;
    std::vector<Row> rows;
    for (const auto& pr : probes) {
      if (!every_vehicle) {
        rows.push_back({ctx.options.vehicle, pr->topic, pr->type, pr->publishers, pr->all.samples(), pr->all.rateHz(),
                        pr->all.spanAfter(start_ns)});
        continue;
      }
      for (const auto& [vehicle, a] : pr->vehicles())
        rows.push_back({vehicle, pr->topic, pr->type, a->writers(), a->samples(), a->rateHz(), a->spanAfter(start_ns)});
    }
    if (json) {
      nlohmann::json doc{{"duration_s", listened_s}, {"topics", nlohmann::json::array()}};
      for (const Row& r : rows) {
        nlohmann::json t{{"topic", r.topic}, {"type", r.type}, {"publishers", r.publishers},
                         {"samples", r.samples}, {"rate_hz", r.rate_hz}, {"first_s", nullptr}, {"last_s", nullptr}};
        if (r.span_s) {
          t["first_s"] = r.span_s->first;
          t["last_s"] = r.span_s->second;
        }
        if (every_vehicle) t["vehicle"] = r.vehicle;
        doc["topics"].push_back(std::move(t));
      }
      std::printf("%s\n", doc.dump().c_str());
      return 0;
    }
    if (every_vehicle) std::printf("%-16s ", "vehicle");
    std::printf("%-24s %-30s %10s %9s %10s\n", "topic", "type", "publishers", "samples", "rate [Hz]");
    for (const Row& r : rows) {
      if (every_vehicle) std::printf("%-16s ", r.vehicle.empty() ? "(default)" : r.vehicle.c_str());
      std::printf("%-24s %-30s %10d %9llu %10.1f\n", r.topic.c_str(), r.type.c_str(), r.publishers,
                  static_cast<unsigned long long>(r.samples), r.rate_hz);
    }
    std::printf("(listened %.2f s)\n", listened_s);
    return 0;
  }, NodeRole::kMonitor);
}
