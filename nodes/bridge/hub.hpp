#pragma once
// The I/O thread's fan-out: the connected WebSocket clients, each sample of a channel to
// the clients subscribed to it (its CDR payload shared by all of them; its JSON text made
// once, for the first JSON client that needs it), status messages to every client, and
// once a second a `status` about each client that is dropping messages. Only the I/O
// thread calls it; the counters are read by the health thread.
#include <atomic>
#include <functional>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "channels.hpp"
#include "fcs/runtime/latency_log.hpp"
#include "protocol.hpp"
#include "topic_ring.hpp"

namespace fcs::bridge {

class WsSession;

/// One sample on its way out: what every client's MessageData carries.
class Outgoing {
 public:
  Outgoing(const Channel& c, Sample& s) : channel_(c), sample_(s) {}
  const Channel& channel() const { return channel_; }
  std::uint64_t stampNs() const { return sample_.stamp_ns; }
  std::int64_t arrivalNs() const { return sample_.arrival_ns; }
  /// The DDS payload as received.
  const std::shared_ptr<const std::string>& cdr() const;
  /// The field table's JSON object (nullptr when the payload does not decode).
  const std::shared_ptr<const std::string>& json() const;

 private:
  const Channel& channel_;
  Sample& sample_;
  mutable std::shared_ptr<const std::string> cdr_, json_;
  mutable bool json_tried_ = false;
};

struct HubConfig {
  std::size_t queue_frames = 1024;  ///< data frames a client's queue holds
  std::size_t max_clients = 32;
  std::map<std::string, std::string> metadata;  ///< serverInfo's
};

class Hub {
 public:
  Hub(const std::vector<Channel>& channels, HubConfig config, spdlog::logger& log, runtime::LatencyLog* send_latency);

  const std::vector<Channel>& channels() const { return channels_; }
  const Channel* channel(std::uint32_t id) const;
  const HubConfig& config() const { return config_; }
  bool full() const { return sessions_.size() >= config_.max_clients; }

  /// A client whose handshake completed / that is gone.
  void join(const std::shared_ptr<WsSession>& s);
  /// (safe while the hub iterates its clients: the client goes once the iteration ends)
  void leave(std::uint64_t id, const std::string& why);
  std::uint64_t nextId() { return ++last_id_; }

  void dispatch(const Outgoing& sample);
  void broadcast(const Frame& f);
  void status(StatusLevel level, const std::string& message, const std::string& id);
  /// The once-a-second report of the clients that dropped messages since the last one.
  void reportDrops();
  /// Closes every client (the bridge stops).
  void closeAll();

  spdlog::logger& log() const { return log_; }
  runtime::LatencyLog* sendLatency() const { return send_latency_; }
  /// Messages handed to clients' sockets / dropped by a client's full queue, over all clients.
  std::atomic<std::uint64_t> forwarded{0}, dropped{0};

 private:
  void forEach(const std::function<void(WsSession&)>& f);
  void remove(std::uint64_t id);

  const std::vector<Channel>& channels_;
  const HubConfig config_;
  spdlog::logger& log_;
  runtime::LatencyLog* send_latency_;
  bool iterating_ = false;
  std::vector<std::uint64_t> leaving_;
  std::map<std::uint64_t, std::shared_ptr<WsSession>> sessions_;
  std::map<std::uint64_t, std::map<std::uint32_t, std::uint64_t>> reported_;  ///< drops already reported
  std::uint64_t last_id_ = 0;
};

}  // namespace fcs::bridge
