#pragma once
// The channels fcs_bridge advertises: one per topic of kTopicTable (less those --topics
// leaves out), id = the topic's place in the table + 1, so an id means the same topic on
// every bridge of this build. Each carries its two schemas (the self-contained IDL text the
// MCAP recorder embeds, and a JSON Schema made from the field table) and the conversion of
// its CDR payloads to the JSON channels' objects.
#include <cstdint>
#include <string>
#include <vector>

namespace fcs::bridge {

struct Channel {
  std::uint32_t id;
  std::string topic;
  std::string type;         ///< fully scoped: fcs::msg::StateEstimate
  std::string idl_schema;   ///< schemaEncoding omgidl
  std::string json_schema;  ///< schemaEncoding jsonschema
  /// The payload (CDR, encapsulation included) as the JSON object of field_json.hpp; "" when
  /// it does not decode as the type.
  std::string (*to_json)(const std::uint8_t* data, std::size_t size);
};

/// The channels of `topics` (empty: every topic), in table order; throws
/// std::invalid_argument naming an unknown topic and the known ones.
std::vector<Channel> makeChannels(const std::vector<std::string>& topics);

/// Decoders the event watch needs (false: the payload does not decode).
bool decodeHealth(const std::uint8_t* data, std::size_t size, std::string& node, int& state);
bool decodeControllerMode(const std::uint8_t* data, std::size_t size, int& mode);

}  // namespace fcs::bridge
