#pragma once
// The TCP acceptor of the one port that serves HTTP and WebSocket: each connection
// becomes an HttpSession. An accept that fails (out of file descriptors) is retried after
// 100 ms rather than ending the server.
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <memory>

#include "http_session.hpp"

namespace fcs::bridge {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  /// Binds and listens; throws std::runtime_error naming the address when it cannot.
  Listener(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& at, Hub& hub, const HttpConfig& config);
  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  void start();
  void stop();

 private:
  void doAccept();

  boost::asio::io_context& io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer retry_;
  Hub& hub_;
  const HttpConfig& config_;
};

}  // namespace fcs::bridge
