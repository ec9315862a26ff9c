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
/// "config error: <file>: <key>: <reason>" (": <key>" left out when empty), after
/// "--param <text>: " when a --param override made the offending value.
struct ConfigError : std::runtime_error {
  ConfigError(const std::string& file_path, const std::string& key_path, const std::string& why,
              const std::string& param_text = "");

  std::string file;    ///< path of the offending file, as given to the loader; empty for a bad --param
  std::string key;     ///< dotted key path, e.g. "filter1.wn_radps" or "steps[2].channel"; empty for file-level errors
  std::string reason;  ///< what is wrong and what is allowed
  std::string param;   ///< the --param override (FILE.KEY=VALUE) at fault, if one was
};

/// The config files, by the name --param gives them: the file stem, and "scenario"
/// for scenarios/<scenario_name>.yaml. In load order.
const std::vector<std::string>& configFiles();

/// The config files a node loads (a subset of configFiles(), in its order): every node
/// loads airframe and plant (the shared airframe and sample period), a node that
/// reads topics failsafe (the validation of every sample) and one that ends with a
/// lockstep run scenario (its length), plus the files of its own component.
/// `node` is the executable name (fcs_controller_node, fcs_record, ...); another (a node
/// of one's own) loads airframe, plant, failsafe and scenario.
std::vector<std::string> nodeFiles(const std::string& node);

/// Loads airframe.yaml, actuators.yaml, plant.yaml, noise.yaml, ekf.yaml,
/// controller.yaml, failsafe.yaml and scenarios/<scenario_name>.yaml from `dir`. The sample
/// period of plant.yaml is copied into the EKF and the controller.
fcs::ClosedLoopConfig loadConfig(const std::filesystem::path& dir, const std::string& scenario_name = "paper");

/// Loads only `files` (names of configFiles(); airframe and plant are always loaded) from
/// `dir`, each with its `params` applied: the other files are never opened and their parts
/// of the result keep the core's defaults (the caller must not use them). The check across
/// failsafe.yaml and controller.yaml runs when both are loaded.
/// A param is FILE.KEY.PATH=VALUE (e.g. controller.filter1.wn_radps=6, ekf.sigma_alpha_deg=0.5,
/// plant.disturbance.d1_radps=[0,0,0]): VALUE, parsed as YAML (flow syntax), replaces that key of
/// the file before the file is checked, so it is checked exactly as the file's own value. The key
/// must be in the file; repeated, the last one wins. Throws ConfigError; one caused by a
/// param (bad form, a file not among `files`, a key not in the file, a bad value) names it first.
fcs::ClosedLoopConfig loadFiles(const std::filesystem::path& dir, const std::string& scenario_name,
                                const std::vector<std::string>& files, const std::vector<std::string>& params = {});

/// For fcs_launch check: would `node` (an executable name, as nodeFiles) start with these
/// --param overrides on the config directory `dir` and scenario? Loads the node's files
/// (nodeFiles(node)) with `params` applied, exactly as the node does when it starts, and
/// throws the ConfigError the node would exit 2 with; returns when the node would start.
/// Reads only those files, starts nothing, no side effects.
void checkOverrides(const std::filesystem::path& dir, const std::string& node, const std::vector<std::string>& params,
                    const std::string& scenario_name = "paper");

/// One scenario file (duration_s, trim, steps).
fcs::ScenarioConfig loadScenario(const std::filesystem::path& file);

/// One airframe file (geometry, mass, inertia, atmosphere, aero_ref_x_m, aero).
fcs::AirframeConfig loadAirframe(const std::filesystem::path& file);

/// Names (file stems, sorted) of the scenarios in `dir`/scenarios.
std::vector<std::string> availableScenarios(const std::filesystem::path& dir);

}  // namespace fcs::config
