#include "http_session.hpp"

#include <boost/beast/websocket.hpp>

#include "request_target.hpp"
#include "ws_session.hpp"

namespace fcs::bridge {

namespace beast = boost::beast;
namespace http = beast::http;
namespace asio = boost::asio;

namespace {

constexpr std::uint32_t kMaxHeaderBytes = 16 * 1024;
constexpr std::uint64_t kMaxBodyBytes = 16 * 1024;  // (GET and upgrades carry none)

/// Beast 1.74 speaks boost::string_view.
std::string_view view(beast::string_view s) { return {s.data(), s.size()}; }

/// Equal strings in a time that does not depend on where they differ.
bool sameToken(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string peerOf(const asio::ip::tcp::socket& s) {
  beast::error_code ec;
  const auto ep = s.remote_endpoint(ec);
  return ec ? "?" : ep.address().to_string() + ":" + std::to_string(ep.port());
}

}  // namespace

HttpSession::HttpSession(asio::ip::tcp::socket&& socket, Hub& hub, const HttpConfig& config)
    : stream_(std::move(socket)), hub_(hub), config_(config), peer_(peerOf(stream_.socket())) {}

void HttpSession::start() { doRead(); }

void HttpSession::doRead() {
  parser_.emplace();
  parser_->header_limit(kMaxHeaderBytes);
  parser_->body_limit(kMaxBodyBytes);
  stream_.expires_after(std::chrono::seconds(10));
  http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->onRead(ec);
  });
}

void HttpSession::onRead(beast::error_code ec) {
  if (ec == http::error::end_of_stream) {
    stream_.socket().shutdown(asio::ip::tcp::socket::shutdown_send, ec);
    return;
  }
  if (ec == http::error::header_limit || ec == http::error::body_limit) {
    Request r;  // (what was read is no request to answer to)
    r.version(11);
    return respondText(r, http::status::request_header_fields_too_large, "request too large\n", true);
  }
  if (ec.category() == beast::http::make_error_code(http::error::bad_method).category()) {
    Request r;
    r.version(11);
    return respondText(r, http::status::bad_request, "not an HTTP request (" + ec.message() + ")\n", true);
  }
  if (ec) return;  // timeout or reset: nothing to answer
  Request request = parser_->release();
  if (beast::websocket::is_upgrade(request)) return upgrade(std::move(request));
  serveFile(request);
}

void HttpSession::upgrade(Request request) {
  const auto target = parseTarget(view(request.target()));
  if (!target) return respondText(request, http::status::bad_request, "bad request target\n", true);
  if (!config_.token.empty()) {
    std::string presented;
    if (const auto it = target->query.find("token"); it != target->query.end()) presented = it->second;
    const beast::string_view auth = request[http::field::authorization];
    if (presented.empty() && auth.starts_with("Bearer ")) presented = std::string(auth.substr(7));
    if (!sameToken(presented, config_.token))
      return respondText(request, http::status::unauthorized,
                         presented.empty() ? "a token is required: ?token=T or the header Authorization: Bearer T\n"
                                           : "wrong token\n",
                         true);
  }
  Encoding encoding = Encoding::kCdr;
  if (const auto it = target->query.find("encoding"); it != target->query.end()) {
    if (it->second == "json") encoding = Encoding::kJson;
    else if (it->second != "cdr")
      return respondText(request, http::status::bad_request,
                         "unknown encoding '" + it->second.substr(0, 32) + "': ?encoding=cdr (the default) or ?encoding=json\n",
                         true);
  }
  const std::string protocol = chooseSubprotocol(view(request[http::field::sec_websocket_protocol]));
  if (protocol.empty())
    return respondText(request, http::status::bad_request,
                       "this is a Foxglove WebSocket server: offer the subprotocol foxglove.websocket.v1 or "
                       "foxglove.sdk.v1 (Sec-WebSocket-Protocol)\n",
                       true);
  if (hub_.full())
    return respondText(request, http::status::service_unavailable,
                       "too many clients (" + std::to_string(hub_.config().max_clients) + ", --max-clients)\n", true);
  std::make_shared<WsSession>(stream_.release_socket(), hub_, encoding, protocol, peer_)->start(std::move(request));
}

void HttpSession::serveFile(const Request& request) {
  if (request.method() != http::verb::get && request.method() != http::verb::head)
    return respondText(request, http::status::method_not_allowed, "only GET and HEAD\n", false);
  const auto target = parseTarget(view(request.target()));
  const auto file = target ? config_.files.resolve(target->path) : std::nullopt;
  if (!file) return respondText(request, http::status::not_found, "not found\n", false);
  http::file_body::value_type body;
  beast::error_code ec;
  body.open(file->c_str(), beast::file_mode::scan, ec);
  if (ec) return respondText(request, http::status::not_found, "not found\n", false);
  const std::uint64_t size = body.size();
  auto response = std::make_shared<http::response<http::file_body>>(std::piecewise_construct, std::make_tuple(std::move(body)),
                                                                    std::make_tuple(http::status::ok, request.version()));
  response->set(http::field::server, "fcs_bridge");
  response->set(http::field::content_type, std::string(contentType(*file)));
  response->set(http::field::cache_control, "no-cache");
  response->content_length(size);
  response->keep_alive(request.keep_alive());
  if (request.method() == http::verb::head) {
    auto head = std::make_shared<http::response<http::empty_body>>(http::status::ok, request.version());
    head->base() = response->base();
    return write(head);
  }
  write(response);
}

void HttpSession::respondText(const Request& request, http::status status, const std::string& text, bool close) {
  auto response = std::make_shared<http::response<http::string_body>>(status, request.version());
  response->set(http::field::server, "fcs_bridge");
  response->set(http::field::content_type, "text/plain; charset=utf-8");
  response->keep_alive(!close && request.keep_alive());
  response->body() = text;
  response->prepare_payload();
  write(response);
}

template <class Response>
void HttpSession::write(std::shared_ptr<Response> response) {
  http::async_write(stream_, *response, [self = shared_from_this(), response](beast::error_code ec, std::size_t) {
    if (ec) return;
    if (response->need_eof()) {
      self->stream_.socket().shutdown(asio::ip::tcp::socket::shutdown_send, ec);
      return;
    }
    self->doRead();
  });
}

}  // namespace fcs::bridge
