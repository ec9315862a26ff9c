#pragma once
// What fcs_top's DDS listeners saw: per topic counters and each writer's latest sample,
// per node its latest fcs/health report. The listener threads write it (a short lock per
// sample, no I/O, no wait on anything else); the UI thread copies it out once a refresh
// (take), so a slow terminal never holds up a DDS thread for longer than that copy.
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "actuatorsPubSubTypes.h"
#include "fcs/core/writer_arbiter.hpp"
#include "healthPubSubTypes.h"

namespace fcs::top {

/// One writer of a topic: its first sample since fcs_top saw it, and its latest one.
struct WriterSeen {
  std::uint64_t first_seq = 0, seq = 0;            ///< header.seq
  std::int64_t first_stamp_ns = 0, stamp_ns = 0;   ///< header.stamp_ns (the writer's clock at publication)
  std::int64_t arrival_ns = 0;                     ///< CLOCK_MONOTONIC when the latest came
};

/// One topic since fcs_top started.
struct TopicSeen {
  int publishers = 0;               ///< writers matched now
  std::uint64_t samples = 0;
  std::uint64_t bytes = 0;          ///< serialized size of the samples, encapsulation included
  std::uint64_t gaps = 0;           ///< header.seq numbers skipped between two samples of one writer
  std::int64_t last_arrival_ns = 0; ///< CLOCK_MONOTONIC of the latest sample (0: none yet)
  std::map<WriterId, WriterSeen> writers;  ///< the matched writers that sent a sample
};

/// One node, from its fcs/health reports.
struct NodeSeen {
  msg::NodeState state = msg::NODE_STARTING;
  std::uint64_t steps = 0, overruns = 0, stale_inputs = 0, rejected_samples = 0;
  double period_mean_s = 0.0;
  double lateness_max_s = 0.0;       ///< worst of the reports since the previous take()
  std::int64_t last_report_ns = 0;   ///< CLOCK_MONOTONIC of the latest report
  /// The mode of the fcs/controller/status this node publishes (fcs/health has no mode).
  std::optional<msg::ControllerMode> mode;
};

struct Snapshot {
  std::int64_t taken_ns = 0;            ///< CLOCK_MONOTONIC
  std::vector<TopicSeen> topics;        ///< in the order of the topic list given to Seen
  std::map<std::string, NodeSeen> nodes;
};

class Seen {
 public:
  explicit Seen(std::size_t topics) : topics_(topics) {}

  /// A sample of topic `topic` (an index into the topic list) from writer w.
  void sample(std::size_t topic, const WriterId& w, std::uint64_t seq, std::int64_t stamp_ns, std::uint32_t bytes,
              std::int64_t now_ns);
  /// Writer w matched (true) or left (false) the reader of `topic`.
  void matched(std::size_t topic, const WriterId& w, bool matched);
  void health(const msg::NodeHealth& m, std::int64_t now_ns);
  /// The controller mode in the status that `node` publishes.
  void controllerMode(const std::string& node, msg::ControllerMode mode);

  /// A copy of everything; starts a new lateness maximum of each node.
  Snapshot take(std::int64_t now_ns);

 private:
  std::mutex mutex_;
  std::vector<TopicSeen> topics_;
  std::map<std::string, NodeSeen> nodes_;
};

}  // namespace fcs::top
