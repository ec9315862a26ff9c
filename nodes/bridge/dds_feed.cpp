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
};

namespace {

/// The payload as it came (tools/raw_sample.hpp: no decode). Type: RawPubSubType<P>, or for
/// fcs/health, which this node also writes, TypedWriteRawReadType<P> (one TypeSupport per type
/// name in a participant: it serializes the health writer's typed samples and hands this
/// reader the payloads; the reader is created before the health writer, so its type is the
/// topic's).
template <class Type>
struct RawReader : DdsFeed::Reader {
  RawReader(Participant& p, const std::string& topic, TopicRing& ring, const std::function<void()>& wake)
      : reader(p, topic, SampleSink<tools::RawSample>{[&ring, &wake](const tools::RawSample& s, const WriterId&) {
                                                         ring.push(s.bytes.data(), s.bytes.size(), s.header.stamp_ns(),
                                                                   monotonicNs());
                                                         wake();
                                                       },
                                                       {}}) {}
  runtime::Reader<tools::RawSample, Type> reader;
};

}  // namespace

DdsFeed::DdsFeed(Participant& p, const std::vector<Channel>& channels, std::vector<std::unique_ptr<TopicRing>>& rings,
                 std::function<void()> wake)
    : wake_(std::move(wake)) {
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const Channel& c = channels[i];
    TopicRing& ring = *rings[i];
    const bool typed = msg::visitType(c.type, [&](auto info) {
      using PubSubType = typename decltype(info)::PubSubType;
      if (c.topic == kTopicHealth)
        readers_.push_back(std::make_unique<RawReader<tools::TypedWriteRawReadType<PubSubType>>>(p, c.topic, ring, wake_));
      else
        readers_.push_back(std::make_unique<RawReader<tools::RawPubSubType<PubSubType>>>(p, c.topic, ring, wake_));
    });
    if (!typed) throw std::logic_error("no IDL struct " + c.type);
  }
}

DdsFeed::~DdsFeed() = default;

}  // namespace fcs::bridge
