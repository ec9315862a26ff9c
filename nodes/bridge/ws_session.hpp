#pragma once
// One WebSocket client (Boost.Beast): the handshake (subprotocol echoed), serverInfo and
// advertise, its subscriptions, and its bounded send queue written one frame at a time.
// A protocol error gets a `status` naming it and the connection goes on; a frame over
// kMaxClientFrameBytes is closed by Beast (close code 1009, message too big).
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hub.hpp"
#include "send_queue.hpp"

namespace fcs::bridge {

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(boost::asio::ip::tcp::socket&& socket, Hub& hub, Encoding encoding, std::string subprotocol,
            std::string peer);
  /// Completes the handshake of this upgrade request.
  void start(boost::beast::http::request<boost::beast::http::string_body> request);

  std::uint64_t id() const { return id_; }
  const std::string& peer() const { return peer_; }
  Encoding encoding() const { return encoding_; }
  const SendQueue& queue() const { return queue_; }

  /// The sample to each of this client's subscriptions of its channel.
  void offer(const Outgoing& sample);
  /// A frame for this client (dropped if it is a data frame and the queue is full).
  void send(Frame f);
  /// Ends the connection with a close frame (then the socket).
  void close(const std::string& reason);

 private:
  void onAccept(boost::beast::error_code ec);
  void doRead();
  void onRead(boost::beast::error_code ec);
  void handle(const std::string& text);
  void doWrite();
  void onWrite(boost::beast::error_code ec);
  void sendStatus(StatusLevel level, const std::string& message);
  void end(const std::string& why);

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  Hub& hub_;
  const Encoding encoding_;
  const std::string subprotocol_, peer_;
  const std::uint64_t id_;
  boost::beast::flat_buffer read_buffer_;
  SendQueue queue_;
  Frame in_flight_;
  bool writing_ = false, joined_ = false, ended_ = false;
  std::map<std::uint32_t, std::uint32_t> channel_of_;               ///< subscription id -> channel id
  std::map<std::uint32_t, std::vector<std::uint32_t>> subscribed_;  ///< channel id -> subscription ids
};

}  // namespace fcs::bridge
