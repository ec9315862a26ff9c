#include "dds_feed.hpp"

#include <stdexcept>

#include "fcs/msg/fields.hpp"
#include "fcs/runtime/clock.hpp"
#include "fcs/runtime/topics.hpp"
#include "raw_sample.hpp"

namespace fcs::bridge {

using namespace fcs::runtime;

struct DdsFeed::Reader {
  virtual ~Reader() = default;
  virtual int matchedWriters() const = 0;
};

namespace {

/// The payload as it came (tools/raw_sample.hpp: no decode).
template <class PubSubType>
struct RawReader : DdsFeed::Reader {
  RawReader(Participant& p, const std::string& topic, TopicRing& ring, const std::function<void()>& wake)
      : reader(p, topic, SampleSink<tools::RawSample>{[&ring, &wake](const tools::RawSample& s, const WriterId&) {
                                                         ring.push(s.bytes.data(), s.bytes.size(), s.header.stamp_ns(),
                                                                   monotonicNs());
                                                         wake();
                                                       },
                                                       {}}) {}
  int matchedWriters() const override { return reader.matchedWriters(); }
  runtime::Reader<tools::RawSample, tools::RawPubSubType<PubSubType>> reader;
};

/// fcs/health, which this node also writes: in one participant a type has one TypeSupport
/// and the health writer has NodeHealth's real one, so the samples are decoded and
/// serialized again by the same fastddsgen code (the bytes the node sent; as fcs_record).
struct HealthReader : DdsFeed::Reader {
  HealthReader(Participant& p, TopicRing& ring, const std::function<void()>& wake)
      : payload(msg::NodeHealthPubSubType().m_typeSize),
        reader(p, kTopicHealth, SampleSink<msg::NodeHealth>{[this, &ring, &wake](const msg::NodeHealth& m, const WriterId&) {
                                                              // (serialize takes a non-const pointer but only reads)
                                                              if (!type.serialize(const_cast<msg::NodeHealth*>(&m), &payload)) return;
                                                              ring.push(payload.data, payload.length, m.header().stamp_ns(),
                                                                        monotonicNs());
                                                              wake();
                                                            },
                                                            {}}) {}
  int matchedWriters() const override { return reader.matchedWriters(); }
  msg::NodeHealthPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  runtime::HealthReader reader;
};

}  // namespace

DdsFeed::DdsFeed(Participant& p, const std::vector<Channel>& channels, std::vector<std::unique_ptr<TopicRing>>& rings,
                 std::function<void()> wake)
    : wake_(std::move(wake)) {
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const Channel& c = channels[i];
    TopicRing& ring = *rings[i];
    if (c.topic == kTopicHealth) {
      readers_.push_back(std::make_unique<HealthReader>(p, ring, wake_));
      continue;
    }
    const bool typed = msg::visitType(c.type, [&](auto info) {
      readers_.push_back(std::make_unique<RawReader<typename decltype(info)::PubSubType>>(p, c.topic, ring, wake_));
    });
    if (!typed) throw std::logic_error("no IDL struct " + c.type);
  }
}

DdsFeed::~DdsFeed() = default;

std::vector<int> DdsFeed::matchedWriters() const {
  std::vector<int> n;
  for (const auto& r : readers_) n.push_back(r->matchedWriters());
  return n;
}

}  // namespace fcs::bridge
