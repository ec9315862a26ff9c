#include "ws_session.hpp"

#include <algorithm>
#include <array>

#include "fcs/runtime/clock.hpp"

namespace fcs::bridge {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;

WsSession::WsSession(asio::ip::tcp::socket&& socket, Hub& hub, Encoding encoding, std::string subprotocol,
                     std::string peer)
    : ws_(std::move(socket)),
      hub_(hub),
      encoding_(encoding),
      subprotocol_(std::move(subprotocol)),
      peer_(std::move(peer)),
      id_(hub.nextId()),
      queue_(hub.config().queue_frames) {}

void WsSession::start(http::request<http::string_body> request) {
  beast::get_lowest_layer(ws_).expires_never();  // (the HTTP read's timeout) the websocket has its own
  // A fixed kernel send buffer: Linux grows an autotuned one to megabytes, which for a slow
  // client means seconds of stale samples queued where no drop can be counted; 256 KiB is
  // still over half a second of every topic.
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().set_option(asio::socket_base::send_buffer_size(kSendBufferBytes), ignored);
  websocket::stream_base::timeout timeout = websocket::stream_base::timeout::suggested(beast::role_type::server);
  // A client that answers no ping for 20 s is gone (a stalled one too: it reads nothing).
  timeout.idle_timeout = std::chrono::seconds(20);
  timeout.keep_alive_pings = true;
  ws_.set_option(timeout);
  ws_.set_option(websocket::stream_base::decorator([protocol = subprotocol_](websocket::response_type& res) {
    res.set(http::field::sec_websocket_protocol, protocol);
    res.set(http::field::server, "fcs_bridge");
  }));
  ws_.read_message_max(kMaxClientFrameBytes);
  ws_.auto_fragment(false);  // one frame per message (Beast would cut them at 4 KiB)
  ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->onAccept(ec); });
}

void WsSession::onAccept(beast::error_code ec) {
  if (ec) return;  // (the handshake failed: nothing to undo)
  joined_ = true;
  hub_.join(shared_from_this());
  Frame info;
  info.binary = false;
  info.droppable = false;
  info.body = std::make_shared<const std::string>(serverInfoJson("fcs_bridge-" + std::to_string(id_), hub_.config().metadata));
  send(info);
  Frame advertise = info;
  advertise.body = std::make_shared<const std::string>(advertiseJson(hub_.channels(), encoding_));
  send(advertise);
  doRead();
}

void WsSession::doRead() {
  ws_.async_read(read_buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onRead(ec); });
}

void WsSession::onRead(beast::error_code ec) {
  if (ec) return end(ec == websocket::error::message_too_big ? "a frame larger than 1 MiB (closed, code 1009)" : ec.message());
  if (!ws_.got_text()) {
    sendStatus(StatusLevel::kError, "binary frames are not accepted: this bridge is read-only (no clientPublish); "
                                    "send JSON text: subscribe or unsubscribe");
  } else {
    handle(beast::buffers_to_string(read_buffer_.data()));
  }
  read_buffer_.consume(read_buffer_.size());
  if (!ended_) doRead();
}

void WsSession::handle(const std::string& text) {
  const ClientOp op = parseClientOp(text);
  if (op.kind == ClientOp::Kind::kError) return sendStatus(StatusLevel::kError, op.error);
  if (op.kind == ClientOp::Kind::kSubscribe) {
    for (const auto& [sub, channel] : op.subscribe) {
      if (!hub_.channel(channel)) {
        sendStatus(StatusLevel::kError, "subscribe: unknown channel " + std::to_string(channel) +
                                            " (subscribe to a channel id of the advertise message)");
        continue;
      }
      if (channel_of_.size() >= kMaxSubscriptions) {
        sendStatus(StatusLevel::kError, "subscribe: at most " + std::to_string(kMaxSubscriptions) +
                                            " subscriptions per client (subscription " + std::to_string(sub) +
                                            " refused): unsubscribe some first");
        continue;
      }
      if (const auto it = channel_of_.find(sub); it != channel_of_.end()) {
        sendStatus(StatusLevel::kError, "subscribe: subscription id " + std::to_string(sub) + " is in use (channel " +
                                            std::to_string(it->second) + "): unsubscribe it first or choose another id");
        continue;
      }
      channel_of_[sub] = channel;
      subscribed_[channel].push_back(sub);
    }
    return;
  }
  for (const std::uint32_t sub : op.unsubscribe) {
    const auto it = channel_of_.find(sub);
    if (it == channel_of_.end()) {
      sendStatus(StatusLevel::kWarning, "unsubscribe: no subscription with id " + std::to_string(sub));
      continue;
    }
    auto& subs = subscribed_[it->second];
    subs.erase(std::remove(subs.begin(), subs.end(), sub), subs.end());
    channel_of_.erase(it);
  }
}

void WsSession::offer(const Outgoing& sample) {
  const auto it = subscribed_.find(sample.channel().id);
  if (it == subscribed_.end() || it->second.empty()) return;
  const auto& body = encoding_ == Encoding::kJson ? sample.json() : sample.cdr();
  if (!body) return;  // (a payload that does not decode has no JSON: it cannot be shown)
  for (const std::uint32_t sub : it->second) {
    Frame f;
    f.channel = sample.channel().id;
    f.body = body;
    f.arrival_ns = sample.arrivalNs();
    messageDataHead(f, sub, sample.stampNs());
    send(std::move(f));
  }
}

void WsSession::send(Frame f) {
  if (ended_) return;
  queue_.push(std::move(f));
  if (queue_.overflowed()) return close("not reading: more than " + std::to_string(SendQueue::kMaxControlFrames) +
                                        " control messages waiting");
  if (!writing_) doWrite();
}

void WsSession::doWrite() {
  if (queue_.empty() || ended_) return;
  writing_ = true;
  in_flight_ = queue_.pop();
  if (in_flight_.droppable && in_flight_.channel != 0) {
    hub_.forwarded.fetch_add(1, std::memory_order_relaxed);
    if (runtime::LatencyLog* log = hub_.sendLatency()) log->record(runtime::monotonicNs() - in_flight_.arrival_ns);
  }
  ws_.binary(in_flight_.binary);
  const std::array<asio::const_buffer, 2> buffers{
      asio::buffer(in_flight_.head.data(), in_flight_.head_size),
      in_flight_.body ? asio::buffer(*in_flight_.body) : asio::const_buffer()};
  ws_.async_write(buffers, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->onWrite(ec); });
}

void WsSession::onWrite(beast::error_code ec) {
  writing_ = false;
  in_flight_ = Frame{};
  if (ec) return end(ec.message());
  doWrite();
}

void WsSession::sendStatus(StatusLevel level, const std::string& message) {
  Frame f;
  f.binary = false;
  f.droppable = false;
  f.body = std::make_shared<const std::string>(statusJson(level, message, "client-error"));
  send(std::move(f));
}

void WsSession::close(const std::string& reason) {
  if (ended_) return;
  end(reason);
  // A close frame when the stream can still write one; a stalled peer's socket just closes.
  if (!writing_ && ws_.is_open()) {
    ws_.async_close(websocket::close_reason(websocket::close_code::going_away, reason.substr(0, 120)),
                    [self = shared_from_this()](beast::error_code) {});
  } else {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }
}

void WsSession::end(const std::string& why) {
  if (ended_) return;
  ended_ = true;
  if (joined_) hub_.leave(id_, why);
}

}  // namespace fcs::bridge
