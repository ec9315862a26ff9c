#include "listener.hpp"

#include <stdexcept>

namespace fcs::bridge {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

Listener::Listener(asio::io_context& io, const tcp::endpoint& at, Hub& hub, const HttpConfig& config)
    : io_(io), acceptor_(io), retry_(io), hub_(hub), config_(config) {
  boost::system::error_code ec;
  const std::string where = at.address().to_string() + ":" + std::to_string(at.port());
  acceptor_.open(at.protocol(), ec);
  if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(at, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("cannot listen on " + where + ": " + ec.message());
}

void Listener::start() { doAccept(); }

void Listener::stop() {
  boost::system::error_code ignored;
  retry_.cancel();
  acceptor_.close(ignored);
}

void Listener::doAccept() {
  acceptor_.async_accept(io_, [self = shared_from_this()](boost::system::error_code ec, tcp::socket s) {
    if (ec == asio::error::operation_aborted || !self->acceptor_.is_open()) return;
    if (ec) {
      self->hub_.log().warn("accept: {} (retrying in 100 ms)", ec.message());
      self->retry_.expires_after(std::chrono::milliseconds(100));
      self->retry_.async_wait([self](boost::system::error_code wait_ec) {
        if (!wait_ec) self->doAccept();
      });
      return;
    }
    std::make_shared<HttpSession>(std::move(s), self->hub_, self->config_)->start();
    self->doAccept();
  });
}

}  // namespace fcs::bridge
