#include "protocol.hpp"

#include <nlohmann/json.hpp>

namespace fcs::bridge {

using nlohmann::json;

namespace {

void putLe(std::uint8_t* at, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) at[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

constexpr const char* kAllowedOps = "this server accepts {\"op\":\"subscribe\",\"subscriptions\":[{\"id\":N,\"channelId\":N}]} "
                                    "and {\"op\":\"unsubscribe\",\"subscriptionIds\":[N]} (read-only: no clientPublish)";

/// An unsigned 32-bit integer member of o, or an error naming it.
bool readU32(const json& o, const char* key, const char* where, std::uint32_t& out, std::string& error) {
  const auto it = o.find(key);
  if (it == o.end() || !it->is_number_unsigned() || it->get<std::uint64_t>() > 0xffffffffULL) {
    error = std::string(where) + ": '" + key + "' must be an unsigned 32-bit integer";
    return false;
  }
  out = it->get<std::uint32_t>();
  return true;
}

}  // namespace

std::string chooseSubprotocol(std::string_view offered) {
  // A comma-separated list; answer the first offered that is ours (the client's preference).
  while (!offered.empty()) {
    const std::size_t comma = offered.find(',');
    std::string_view item = offered.substr(0, comma);
    offered = comma == std::string_view::npos ? std::string_view{} : offered.substr(comma + 1);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    for (const char* p : kSubprotocols)
      if (item == p) return p;
  }
  return {};
}

std::string serverInfoJson(const std::string& session_id, const std::map<std::string, std::string>& metadata) {
  return json{{"op", "serverInfo"},
              {"name", "fcs_bridge"},
              {"capabilities", json::array({"time"})},
              {"supportedEncodings", json::array({"cdr", "json"})},
              {"metadata", metadata},
              {"sessionId", session_id}}
      .dump();
}

std::string advertiseJson(const std::vector<Channel>& channels, Encoding encoding) {
  json list = json::array();
  for (const Channel& c : channels) {
    const bool cdr = encoding == Encoding::kCdr;
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", cdr ? "cdr" : "json"},
                    {"schemaName", c.type},
                    {"schema", cdr ? c.idl_schema : c.json_schema},
                    {"schemaEncoding", cdr ? "omgidl" : "jsonschema"}});
  }
  return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string statusJson(StatusLevel level, const std::string& message, const std::string& id) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}, {"id", id}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

ClientOp parseClientOp(std::string_view text) {
  ClientOp op;
  const json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded()) {
    op.error = "malformed JSON (" + std::to_string(text.size()) + " bytes): " + kAllowedOps;
    return op;
  }
  if (!doc.is_object() || !doc.contains("op") || !doc["op"].is_string()) {
    op.error = std::string("a client message must be a JSON object with a string 'op': ") + kAllowedOps;
    return op;
  }
  const std::string name = doc["op"].get<std::string>();
  if (name == "subscribe") {
    const auto subs = doc.find("subscriptions");
    if (subs == doc.end() || !subs->is_array()) {
      op.error = "subscribe: 'subscriptions' must be an array of {\"id\":N,\"channelId\":N}";
      return op;
    }
    for (const json& s : *subs) {
      std::uint32_t id = 0, channel = 0;
      if (!s.is_object()) {
        op.error = "subscribe: each subscription must be an object {\"id\":N,\"channelId\":N}";
        return op;
      }
      if (!readU32(s, "id", "subscribe", id, op.error) || !readU32(s, "channelId", "subscribe", channel, op.error)) return op;
      op.subscribe.emplace_back(id, channel);
    }
    op.kind = ClientOp::Kind::kSubscribe;
    return op;
  }
  if (name == "unsubscribe") {
    const auto ids = doc.find("subscriptionIds");
    if (ids == doc.end() || !ids->is_array()) {
      op.error = "unsubscribe: 'subscriptionIds' must be an array of subscription ids";
      return op;
    }
    for (const json& id : *ids) {
      if (!id.is_number_unsigned() || id.get<std::uint64_t>() > 0xffffffffULL) {
        op.error = "unsubscribe: 'subscriptionIds' must hold unsigned 32-bit integers";
        return op;
      }
      op.unsubscribe.push_back(id.get<std::uint32_t>());
    }
    op.kind = ClientOp::Kind::kUnsubscribe;
    return op;
  }
  op.error = "unknown op '" + name.substr(0, 64) + "': " + kAllowedOps;
  return op;
}

void messageDataHead(Frame& f, std::uint32_t subscription, std::uint64_t timestamp_ns) {
  f.head[0] = 0x01;
  putLe(&f.head[1], subscription, 4);
  putLe(&f.head[5], timestamp_ns, 8);
  f.head_size = 13;
}

Frame timeFrame(std::uint64_t time_ns) {
  Frame f;
  f.channel = 0;
  f.head[0] = 0x02;
  putLe(&f.head[1], time_ns, 8);
  f.head_size = 9;
  return f;
}

}  // namespace fcs::bridge
