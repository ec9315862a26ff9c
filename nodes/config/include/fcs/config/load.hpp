#pragma once
// YAML config loader: reads a config directory (the shipped one is config/)
// into fcs::ClosedLoopConfig. Every key is required and checked; files speak
// degrees for human-facing angles, the structs hold rad (see config/*.yaml).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "fcs/core/closed_loop.hpp"

namespace fcs::config {

/// Any problem with a config file: missing or unparsable file, missing or
/// unknown key, wrong type, value out of range. what() reads
/// "config error: <file>: <key>: <reason>" (": <key>" left out when empty).
struct ConfigError : std::runtime_error {
  ConfigError(const std::string& file_path, const std::string& key_path, const std::string& why);

  std::string file;    ///< path of the offending file, as given to the loader
  std::string key;     ///< dotted key path, e.g. "filter1.wn_radps" or "steps[2].channel"; empty for file-level errors
  std::string reason;  ///< what is wrong and what is allowed
};

/// Loads airframe.yaml, actuators.yaml, plant.yaml, noise.yaml, ekf.yaml,
/// controller.yaml, failsafe.yaml and scenarios/<scenario_name>.yaml from `dir`. The sample
/// period of plant.yaml is copied into the EKF and the controller.
fcs::ClosedLoopConfig loadConfig(const std::filesystem::path& dir, const std::string& scenario_name = "paper");

/// One scenario file (duration_s, trim, steps).
fcs::ScenarioConfig loadScenario(const std::filesystem::path& file);

/// One airframe file (geometry, mass, inertia, atmosphere, aero_ref_x_m, aero).
fcs::AirframeConfig loadAirframe(const std::filesystem::path& file);

/// Names (file stems, sorted) of the scenarios in `dir`/scenarios.
std::vector<std::string> availableScenarios(const std::filesystem::path& dir);

}  // namespace fcs::config
