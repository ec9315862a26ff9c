#pragma once
// fcs_top's DDS side: one reader per topic of kTopicTable, whose listener hands each sample's
// header, serialized size and writer to Seen (and fcs/health and the controller's mode to its
// node table). Nothing here waits on the UI.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fcs/runtime/dds.hpp"
#include "fcs/runtime/topics.hpp"
#include "seen.hpp"

namespace fcs::top {

struct Probe {
  virtual ~Probe() = default;
};

template <class Msg, class PubSubType>
class ProbeOf : public Probe {
 public:
  ProbeOf(runtime::Participant& p, std::size_t index, const char* topic, Seen& seen)
      : participant_(p),
        index_(index),
        seen_(seen),
        // VOLATILE: live samples, not a writer's history (as fcs_topics and fcs_echo)
        reader_(p, topic, runtime::SampleSink<Msg>{[this](const Msg& m, const WriterId& w) { onSample(m, w); },
                                                   [this](const WriterId& w, bool on) { seen_.matched(index_, w, on); }},
                "fcs_state_reader") {}

 private:
  void onSample(const Msg& m, const WriterId& w) {
    const std::int64_t now = runtime::monotonicNs();
    // The serialized size, encapsulation included: what the writer put on the wire for it.
    // (The provider takes a void* of the sample and only reads it.)
    const std::uint32_t bytes = type_.getSerializedSizeProvider(const_cast<Msg*>(&m))();
    seen_.sample(index_, w, m.header().seq(), static_cast<std::int64_t>(m.header().stamp_ns()), bytes, now);
    observe(m, w, now);
  }
  template <class Other>
  void observe(const Other&, const WriterId&, std::int64_t) {}
  void observe(const msg::NodeHealth& m, const WriterId&, std::int64_t now) { seen_.health(m, now); }
  void observe(const msg::ControllerStatus& m, const WriterId& w, std::int64_t) {
    // its writer's participant is the node (discovery); before discovery names it, no row to put it in
    if (const std::string node = participant_.peerOf(w).name; !node.empty()) seen_.controllerMode(node, m.mode());
  }

  runtime::Participant& participant_;
  const std::size_t index_;
  Seen& seen_;
  PubSubType type_;
  runtime::Reader<Msg, PubSubType> reader_;  // last: its listener uses the members above
};

/// The types fcs_top can subscribe to, by IDL name (each one's PubSubType getName()).
using MakeProbe = std::unique_ptr<Probe> (*)(runtime::Participant&, std::size_t, const runtime::TopicInfo&, Seen&);
struct TypeEntry {
  const char* type;
  MakeProbe make;
};
template <class Msg, class PubSubType>
std::unique_ptr<Probe> makeProbe(runtime::Participant& p, std::size_t index, const runtime::TopicInfo& t, Seen& seen) {
  if (PubSubType().getName() != std::string(t.type))  // a wrong line in kTypes would subscribe to another type
    throw std::logic_error(std::string("fcs_top: topic ") + t.name + " is of type " + t.type + ", its probe's is " +
                           PubSubType().getName());
  return std::make_unique<ProbeOf<Msg, PubSubType>>(p, index, t.name, seen);
}
inline constexpr TypeEntry kTypes[] = {
    {"fcs::msg::SimTick", &makeProbe<msg::SimTick, msg::SimTickPubSubType>},
    {"fcs::msg::PlantTruth", &makeProbe<msg::PlantTruth, msg::PlantTruthPubSubType>},
    {"fcs::msg::SensorSample", &makeProbe<msg::SensorSample, msg::SensorSamplePubSubType>},
    {"fcs::msg::StateEstimate", &makeProbe<msg::StateEstimate, msg::StateEstimatePubSubType>},
    {"fcs::msg::AttitudeReference", &makeProbe<msg::AttitudeReference, msg::AttitudeReferencePubSubType>},
    {"fcs::msg::ActuatorCommand", &makeProbe<msg::ActuatorCommand, msg::ActuatorCommandPubSubType>},
    {"fcs::msg::ControllerStatus", &makeProbe<msg::ControllerStatus, msg::ControllerStatusPubSubType>},
    {"fcs::msg::NodeHealth", &makeProbe<msg::NodeHealth, msg::NodeHealthPubSubType>},
    {"fcs::msg::FaultCommand", &makeProbe<msg::FaultCommand, msg::FaultCommandPubSubType>},
};

constexpr bool sameText(const char* a, const char* b) {
  while (*a && *a == *b) ++a, ++b;
  return *a == *b;
}
constexpr const TypeEntry* typeEntry(const char* type) {
  for (const TypeEntry& e : kTypes)
    if (sameText(e.type, type)) return &e;
  return nullptr;
}
constexpr bool everyTopicHasAProbe() {
  for (const runtime::TopicInfo& t : runtime::kTopicTable)
    if (!typeEntry(t.type)) return false;
  return true;
}
static_assert(everyTopicHasAProbe(), "a type of kTopicTable (topics.hpp) is missing from fcs_top's kTypes");

/// A reader for each topic of kTopicTable, in its order (Seen's topic indices).
inline std::vector<std::unique_ptr<Probe>> probeEveryTopic(runtime::Participant& p, Seen& seen) {
  std::vector<std::unique_ptr<Probe>> probes;
  std::size_t index = 0;
  for (const runtime::TopicInfo& t : runtime::kTopicTable)
    probes.push_back(typeEntry(t.type)->make(p, index++, t, seen));
  return probes;
}

}  // namespace fcs::top
