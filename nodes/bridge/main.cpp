// fcs_bridge: a running set, live, over the Foxglove WebSocket protocol (Foxglove,
// Lichtblick, the built-in dashboard) on one port that also serves the dashboard's files.
// Subscribe-only on DDS. docs/live-view.md has the options and the protocol as spoken here.
//
// Threads: the DDS listeners only copy each payload into its channel's ring (topic_ring.hpp)
// and wake the I/O thread; the I/O thread (asio, SCHED_OTHER: it is created before the
// executor raises the main thread's priority) does everything else: conversions, fan-out,
// each client's bounded queue (send_queue.hpp), HTTP. The main thread runs the node's
// executor, which publishes fcs/health (steps = messages sent to clients, rejected_samples =
// messages dropped for slow clients) and ends the run on SIGINT/SIGTERM.
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <csignal>
#include <memory>
#include <optional>
#include <thread>

#include "channels.hpp"
#include "dds_feed.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"
#include "hub.hpp"
#include "listener.hpp"
#include "options.hpp"
#include "pump.hpp"

using namespace fcs;
using namespace fcs::runtime;
namespace asio = boost::asio;

namespace {

constexpr std::size_t kLatencySamples = 4'000'000;  // --latency-dir: ~35 min of 9 topics at 200 Hz to one client

/// No sample comes any more (the feed is gone): the clients get a close frame, and half a
/// second later the I/O thread ends whatever is still open (a stalled client, an idle
/// HTTP keep-alive connection).
void shutDown(asio::io_context& io, bridge::Listener& listener, bridge::Pump& pump, bridge::Hub& hub) {
  asio::post(io, [&io, &listener, &pump, &hub] {
    listener.stop();
    pump.stop();
    hub.closeAll();
    auto grace = std::make_shared<asio::steady_timer>(io, std::chrono::milliseconds(500));
    grace->async_wait([&io, grace](boost::system::error_code) { io.stop(); });
  });
}

int runBridge(NodeContext& ctx, const bridge::BridgeOptions& o) {
  const std::vector<bridge::Channel> channels = bridge::makeChannels(o.topics);
  std::vector<double> max_hz;
  for (const bridge::Channel& c : channels) {
    const auto it = o.max_rate_hz.find(c.topic);
    max_hz.push_back(it == o.max_rate_hz.end() ? 0.0 : it->second);
  }
  bridge::HubConfig hub_config;
  hub_config.queue_frames = o.queue_frames;
  hub_config.max_clients = o.max_clients;
  hub_config.metadata = {{"domain", std::to_string(ctx.options.domain)},
                         {"vehicle", ctx.options.vehicle},
                         {"mode", ctx.options.mode},
                         {"timestamps", "header.stamp_ns: CLOCK_REALTIME when the sample was published [ns]"}};
  std::optional<LatencyLog> latency;
  if (!ctx.options.latency_dir.empty()) latency.emplace(kLatencySamples);

  asio::io_context io(1);
  bridge::Hub hub(channels, hub_config, *ctx.log, latency ? &*latency : nullptr);
  bridge::HttpConfig http;
  http.files.web_dir = o.web_dir.empty() ? bridge::defaultWebDir() : o.web_dir;
  http.token = o.token;
  auto listener = std::make_shared<bridge::Listener>(
      io, asio::ip::tcp::endpoint(asio::ip::make_address(o.bind), o.port), hub, http);
  bridge::Pump pump(io, hub, max_hz);
  const std::string host = o.bind.find(':') != std::string::npos ? "[" + o.bind + "]" : o.bind;
  const std::string at = host + ":" + std::to_string(listener->port());
  ctx.log->info("serving http://{}/ and ws://{}/ ({} channels; the page from {}); {}", at, at, channels.size(),
                http.files.web_dir.string(),
                o.token.empty() ? "no token required (loopback only)" : "token required (?token=T or Authorization: Bearer T)");
  listener->start();
  pump.start();
  std::thread io_thread([&io] { io.run(); });

  int rc = 1;
  try {
    bridge::DdsFeed feed(ctx.participant, channels, pump.rings(), [&pump] { pump.wake(); });
    LoopOptions loop;
    loop.lockstep_wait_s = 0.1;
    loop.stall_watchdog = false;  // a viewer waits for a set as long as it is asked to
    loop.signal_ends_run = true;
    rc = ctx.run(
        Drive::kInput,
        [&](Event) {
          ctx.counters().state = msg::NODE_RUNNING;
          ctx.counters().steps = hub.forwarded.load(std::memory_order_relaxed);
          ctx.counters().rejected_samples = hub.dropped.load(std::memory_order_relaxed) + pump.overwritten();
          return true;
        },
        loop);
  } catch (...) {
    shutDown(io, *listener, pump, hub);
    io_thread.join();
    throw;
  }
  shutDown(io, *listener, pump, hub);
  io_thread.join();
  ctx.log->info("{} messages sent to clients, {} dropped for slow clients, {} not taken in time from DDS",
                hub.forwarded.load(), hub.dropped.load(), pump.overwritten());
  if (latency) {
    ctx.log->info("DDS arrival to WebSocket send: {}", latency->summary());
    ctx.writeLatency("send", *latency);
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  bridge::BridgeOptions o;
  std::signal(SIGPIPE, SIG_IGN);  // a client gone mid-write is an error code, not a signal
  return runNode("fcs_bridge", "a running set over the Foxglove WebSocket protocol, and the dashboard", argc, argv,
                 [&](CLI::App& app) { bridge::addBridgeOptions(app, o); },
                 [&](NodeContext& ctx) { return runBridge(ctx, o); }, NodeRole::kMonitor);
}
