#pragma once
// One TCP connection until it is a WebSocket: Beast reads HTTP requests (bounded headers,
// a 10 s timeout); a WebSocket upgrade is checked (token, subprotocol, ?encoding=) and
// handed to a WsSession, or refused with an HTTP status and a text saying why; any other
// GET/HEAD is a file of the web directory (web_files.hpp).
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <memory>
#include <optional>
#include <string>

#include "hub.hpp"
#include "web_files.hpp"

namespace fcs::bridge {

struct HttpConfig {
  WebFiles files;
  std::string token;  ///< "" : none required
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket&& socket, Hub& hub, const HttpConfig& config);
  void start();

 private:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;
  void doRead();
  void onRead(boost::beast::error_code ec);
  void upgrade(Request request);
  void serveFile(const Request& request);
  /// A text response (an error's reason); closes the connection after it when `close`.
  void respondText(const Request& request, boost::beast::http::status status, const std::string& text, bool close);
  template <class Response>
  void write(std::shared_ptr<Response> response);

  boost::beast::tcp_stream stream_;
  Hub& hub_;
  const HttpConfig& config_;
  std::string peer_;
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
};

}  // namespace fcs::bridge
