#pragma once
// fcs_bridge's own command line (the common node options come from fcs::runtime), checked
// while parsing: a bad value is a usage error (exit 2) that names it, before any DDS entity.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fcs::bridge {

struct BridgeOptions {
  std::uint16_t port = 8765;
  std::string bind = "127.0.0.1";
  std::string token;
  std::vector<std::string> topics;            ///< empty: every topic
  std::vector<std::string> max_rate_specs;    ///< TOPIC=HZ
  std::map<std::string, double> max_rate_hz;  ///< parsed from max_rate_specs
  std::size_t queue_frames = 1024;
  std::size_t max_clients = 32;
  std::filesystem::path web_dir;              ///< empty: defaultWebDir()
  bool loopback = true;                       ///< bind is a loopback address
};

/// Adds the options and a check of the whole (a non-loopback --bind needs --token).
void addBridgeOptions(CLI::App& app, BridgeOptions& o);

/// The installed share/fcs/web next to the executable's prefix, else the source tree's
/// nodes/bridge/web.
std::filesystem::path defaultWebDir();

}  // namespace fcs::bridge
