#pragma once
// A topic's samples as their serialized payload, exactly as they arrived (the CDR
// encapsulation header included): what an MCAP message record carries, with no decode and
// re-encode. RawPubSubType<P> registers under P's type name, so it matches P's writers.
// The header (every fcs type begins with it) is decoded from the payload's start, for the
// record's publish time and sequence.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <vector>

#include "headerPubSubTypes.h"

namespace fcs::tools {

struct RawSample {
  std::vector<std::uint8_t> bytes;  ///< the serialized payload as received
  msg::Header header;               ///< decoded from its start
};

/// The Header at the start of a CDR payload (after its 4-byte encapsulation); false when
/// the payload is too short or not CDR.
inline bool decodeHeader(const std::uint8_t* data, std::size_t size, msg::Header& header) {
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(const_cast<std::uint8_t*>(data)), size);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    header.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
  return true;
}

template <class PubSubType>
class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  RawPubSubType() {
    const PubSubType real;
    setName(real.getName());
    m_typeSize = real.m_typeSize;  // the payload pool's size per sample
    m_isGetKeyDefined = false;     // (no fcs type has a key)
  }
  /// Reading only: the recorder never writes.
  bool serialize(void*, eprosima::fastrtps::rtps::SerializedPayload_t*) override { return false; }
  /// Copies the payload (no allocation once the sample's buffer has grown to the type's size).
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto* s = static_cast<RawSample*>(data);
    s->bytes.assign(payload->data, payload->data + payload->length);
    return decodeHeader(s->bytes.data(), s->bytes.size(), s->header);
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override {
    auto* s = new RawSample;
    s->bytes.reserve(m_typeSize);
    return s;
  }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

/// The type of a topic a node both writes typed and reads raw (fcs/health in fcs_record:
/// its own HealthReporter writes NodeHealth, its recorder reads every node's payload as
/// received). One participant holds one TypeSupport per type name, so this one serves both
/// sides: serialize and the size provider take the writer's typed sample (the fastddsgen
/// code), deserialize and createData the reader's RawSample (DataReaders never call the
/// first two, DataWriters never the last two). Participant::topic keeps the first type a
/// topic name was created with, so the raw reader's topic must be created first; a writer
/// of P is then given this type (WritesAs), and the other order is refused there, loudly.
template <class PubSubType>
class TypedWriteRawReadType : public RawPubSubType<PubSubType> {
 public:
  using WritesAs = PubSubType;  ///< (Participant::topic)
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    return typed_.serialize(data, payload);
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return typed_.getSerializedSizeProvider(data);
  }

 private:
  PubSubType typed_;
};

}  // namespace fcs::tools
