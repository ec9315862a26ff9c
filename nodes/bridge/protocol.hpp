#pragma once
// The Foxglove WebSocket protocol's messages as fcs_bridge speaks them (server side;
// /work/shared notes: serverInfo, advertise, status as JSON text; MessageData 0x01 and Time
// 0x02 as binary, little endian) and the client operations it accepts.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "channels.hpp"
#include "send_queue.hpp"

namespace fcs::bridge {

/// The subprotocols accepted (the older clients' and the Foxglove SDK's: the same layout).
inline constexpr const char* kSubprotocols[] = {"foxglove.websocket.v1", "foxglove.sdk.v1"};
/// Frames from a client larger than this are refused (its operations are small JSON).
inline constexpr std::size_t kMaxClientFrameBytes = 1 << 20;
/// The kernel send buffer of a client's socket (ws_session.cpp).
inline constexpr int kSendBufferBytes = 256 * 1024;
/// Subscriptions a client may hold: each sends every sample of its channel once more, so
/// thousands on one channel would make one client cost the I/O thread what thousands do.
inline constexpr std::size_t kMaxSubscriptions = 64;

/// How a connection's channels carry their messages: the DDS payload as received, or
/// the field table's JSON objects (?encoding=json).
enum class Encoding { kCdr, kJson };

/// The subprotocol to answer a Sec-WebSocket-Protocol offer with ("" when it offers neither).
std::string chooseSubprotocol(std::string_view offered);

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

std::string serverInfoJson(const std::string& session_id, const std::map<std::string, std::string>& metadata);
std::string advertiseJson(const std::vector<Channel>& channels, Encoding encoding);
std::string statusJson(StatusLevel level, const std::string& message, const std::string& id);

/// A client's text frame, parsed. kError: `error` says what was wrong and what is allowed.
struct ClientOp {
  enum class Kind { kSubscribe, kUnsubscribe, kError } kind = Kind::kError;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscribe;  ///< (subscription id, channel id)
  std::vector<std::uint32_t> unsubscribe;                          ///< subscription ids
  std::string error;
};
ClientOp parseClientOp(std::string_view text);

/// A MessageData frame's head: 0x01, subscription id, timestamp [ns].
void messageDataHead(Frame& f, std::uint32_t subscription, std::uint64_t timestamp_ns);
/// A Time frame: 0x02, the set's time [ns] (head only).
Frame timeFrame(std::uint64_t time_ns);

}  // namespace fcs::bridge
