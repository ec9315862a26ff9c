#include "options.hpp"

#include <boost/asio/ip/address.hpp>
#include <charconv>
#include <cmath>

#include "channels.hpp"
#include "fcs/config/default_dir.hpp"

#ifndef FCS_BRIDGE_WEB_SOURCE_DIR
#error "FCS_BRIDGE_WEB_SOURCE_DIR (the source tree's nodes/bridge/web) must be defined"
#endif
#ifndef FCS_BRIDGE_WEB_INSTALLED_RELDIR
#error "FCS_BRIDGE_WEB_INSTALLED_RELDIR (the installed web directory relative to the installed bin/) must be defined"
#endif

namespace fcs::bridge {

namespace fs = std::filesystem;

void addBridgeOptions(CLI::App& app, BridgeOptions& o) {
  app.add_option("--port", o.port, "TCP port of HTTP and WebSocket (0: any free one, logged)");
  app.add_option("--bind", o.bind, "address to listen on; other than loopback it needs --token");
  app.add_option("--token", o.token, "clients must present it: ?token=T or the header Authorization: Bearer T");
  app.add_option("--topics", o.topics, "only these topics (comma-separated; default every fcs topic)")->delimiter(',');
  app.add_option("--max-rate-hz", o.max_rate_specs, "TOPIC=HZ: send at most HZ samples a second of TOPIC (repeatable)");
  app.add_option("--queue", o.queue_frames, "messages a client's send queue holds; a slower client loses the oldest")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20));
  app.add_option("--max-clients", o.max_clients, "WebSocket clients at once (more are refused, HTTP 503)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1024}));
  app.add_option("--web-dir", o.web_dir, "the dashboard's files (default: the installed share/fcs/web)")
      ->check(CLI::ExistingDirectory);
  app.callback([&o] {
    boost::system::error_code ec;
    const auto address = boost::asio::ip::make_address(o.bind, ec);
    if (ec) throw CLI::ValidationError("--bind", "'" + o.bind + "' is not an IP address");
    o.loopback = address.is_loopback();
    if (!o.loopback && o.token.empty())
      throw CLI::ValidationError("--bind", o.bind + " is not loopback: give --token T (clients present it) to serve it");
    try {
      makeChannels(o.topics);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--topics", e.what());
    }
    for (const std::string& spec : o.max_rate_specs) {
      const std::size_t eq = spec.rfind('=');
      double hz = 0.0;
      const char* end = spec.data() + spec.size();
      const auto parsed = eq == std::string::npos ? std::from_chars_result{spec.data(), std::errc::invalid_argument}
                                                  : std::from_chars(spec.data() + eq + 1, end, hz);
      if (eq == std::string::npos || parsed.ec != std::errc() || parsed.ptr != end || !std::isfinite(hz) || hz <= 0.0)
        throw CLI::ValidationError("--max-rate-hz", "'" + spec + "': give TOPIC=HZ with HZ > 0, e.g. fcs/estimate=20");
      const std::string topic = spec.substr(0, eq);
      try {
        makeChannels({topic});
      } catch (const std::invalid_argument& e) {
        throw CLI::ValidationError("--max-rate-hz", e.what());
      }
      o.max_rate_hz[topic] = hz;
    }
  });
}

fs::path defaultWebDir() { return config::installedOrSource(FCS_BRIDGE_WEB_INSTALLED_RELDIR, FCS_BRIDGE_WEB_SOURCE_DIR); }

}  // namespace fcs::bridge
