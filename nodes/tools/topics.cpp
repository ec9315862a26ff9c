// fcs_topics [--duration S] [--json]: like `ros2 topic list` + `ros2 topic hz`.
// Subscribes to every fcs topic for S seconds (default 2), then prints one row
// per topic: name, type, publishers (most writers matched at once), samples received and
// the measured rate.
//
// It publishes nothing itself (no executor, hence no fcs/health report), so
// it never counts itself as a publisher of fcs/health.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

/// Arrival statistics of one topic, updated from its listener thread.
class Arrivals {
 public:
  void record(std::int64_t now_ns) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (samples_++ == 0) first_ns_ = now_ns;
    last_ns_ = now_ns;
  }
  std::uint64_t samples() {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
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
};

struct Probe {
  virtual ~Probe() = default;
  virtual int matchedWriters() const = 0;
  /// Publishers: the most writers matched at once during the window, so a run
  /// that ends inside the window still shows who published.
  void sample() { publishers = std::max(publishers, matchedWriters()); }
  std::string topic, type;
  Arrivals arrivals;
  int publishers = 0;
};

template <class Msg, class PubSubType>
struct ProbeOf : Probe {
  ProbeOf(Participant& p, const char* name)
      // VOLATILE: the measured rate is of live samples, not of a writer's history
      : reader(p, name, [this](const Msg&) { arrivals.record(monotonicNs()); }, "fcs_state_reader") {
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

std::string jsonString(const std::string& s) { return "\"" + s + "\""; }  // topic and type names need no escaping

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  const auto options = [&](CLI::App& app) { app.add_flag("--json", json, "print one JSON document instead of a table"); };
  return runNode("fcs_topics", "list the fcs topics with publishers and rates", argc, argv, options, [&](NodeContext& ctx) {
    // --duration is the common node option (realtime run length); here it is the listening window.
    const double window_s = ctx.options.duration_s > 0.0 ? ctx.options.duration_s : 2.0;
    Participant& p = ctx.participant;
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
    const auto start = std::chrono::steady_clock::now();
    const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(window_s));
    while (!stopFlag().load() && std::chrono::steady_clock::now() < end) {
      ctx.wakeup.waitUntil(std::min(end, std::chrono::steady_clock::now() + std::chrono::milliseconds(20)));
      for (const auto& pr : probes) pr->sample();
    }
    const double listened_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    if (json) {
      std::printf("{\"duration_s\":%.3f,\"topics\":[", listened_s);
      for (std::size_t i = 0; i < probes.size(); ++i) {
        Probe& pr = *probes[i];
        std::printf("%s{\"topic\":%s,\"type\":%s,\"publishers\":%d,\"samples\":%llu,\"rate_hz\":%.3f}", i ? "," : "",
                    jsonString(pr.topic).c_str(), jsonString(pr.type).c_str(), pr.publishers,
                    static_cast<unsigned long long>(pr.arrivals.samples()), pr.arrivals.rateHz());
      }
      std::printf("]}\n");
      return 0;
    }
    std::printf("%-24s %-30s %10s %9s %10s\n", "topic", "type", "publishers", "samples", "rate [Hz]");
    for (const auto& pr : probes)
      std::printf("%-24s %-30s %10d %9llu %10.1f\n", pr->topic.c_str(), pr->type.c_str(), pr->publishers,
                  static_cast<unsigned long long>(pr->arrivals.samples()), pr->arrivals.rateHz());
    std::printf("(listened %.2f s)\n", listened_s);
    return 0;
  });
}
