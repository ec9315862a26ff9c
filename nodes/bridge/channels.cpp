#include "channels.hpp"

#include <cstring>
#include <stdexcept>

#include "fcs/msg/idl_schemas.hpp"
#include "fcs/runtime/field_json.hpp"
#include "fcs/runtime/topics.hpp"

namespace fcs::bridge {

namespace {

/// A CDR payload into a fastddsgen sample (the type's own deserializer).
template <class Info>
bool decode(const std::uint8_t* data, std::size_t size, typename Info::Type& out) {
  typename Info::PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, &out);
  } catch (const std::exception&) {  // (fastcdr throws on a short buffer)
    return false;
  }
}

template <class Info>
std::string payloadJson(const std::uint8_t* data, std::size_t size) {
  typename Info::Type m;
  return decode<Info>(data, size, m) ? runtime::toJsonText(m) : std::string();
}

}  // namespace

std::vector<Channel> makeChannels(const std::vector<std::string>& topics) {
  std::vector<Channel> all;
  std::string known;
  for (std::size_t i = 0; i < std::size(runtime::kTopicTable); ++i) {
    const runtime::TopicInfo& t = runtime::kTopicTable[i];
    const msg::IdlSchema* idl = msg::idlSchemaOf(t.type);
    if (!idl) throw std::logic_error(std::string("no IDL schema for ") + t.type);
    Channel c{static_cast<std::uint32_t>(i + 1), t.name, t.type, idl->text, {}, nullptr};
    const bool typed = msg::visitType(t.type, [&](auto info) {
      using Info = decltype(info);
      c.json_schema = runtime::jsonSchema<typename Info::Type>().dump();
      c.to_json = &payloadJson<Info>;
    });
    if (!typed) throw std::logic_error(std::string("kTopicTable: no IDL struct ") + t.type);
    all.push_back(std::move(c));
    known += (known.empty() ? "" : ", ") + std::string(t.name);
  }
  if (topics.empty()) return all;
  for (const std::string& name : topics) {
    bool found = false;
    for (const Channel& c : all) found = found || c.topic == name;
    if (!found) throw std::invalid_argument("unknown topic '" + name + "' (the topics: " + known + ")");
  }
  std::vector<Channel> chosen;
  for (Channel& c : all)
    for (const std::string& name : topics)
      if (c.topic == name) {
        chosen.push_back(std::move(c));
        break;
      }
  return chosen;
}

bool decodeHealth(const std::uint8_t* data, std::size_t size, std::string& node, int& state) {
  msg::NodeHealth m;
  if (!decode<msg::TypeInfo<msg::NodeHealth>>(data, size, m)) return false;
  node = m.node().to_string();
  state = static_cast<int>(m.state());
  return true;
}

bool decodeControllerMode(const std::uint8_t* data, std::size_t size, int& mode) {
  msg::ControllerStatus m;
  if (!decode<msg::TypeInfo<msg::ControllerStatus>>(data, size, m)) return false;
  mode = static_cast<int>(m.mode());
  return true;
}

}  // namespace fcs::bridge
