#pragma once
// A preset (config/presets/NAME.yaml): a named set of parameter overrides, the
// --param FILE.KEY=VALUE lines of a node or the params: of a node-set entry, kept
// in one file so fcs_sim and the nodes fly the same values. It goes through the
// loader's override path (loadFiles), so each value is checked exactly as the
// file's own. The file:
//   description: what the preset is for and what it costs
//   params: [controller.filter1.wn_radps=12, ...]   (a sequence of FILE.KEY=VALUE)
#include <filesystem>
#include <string>
#include <vector>

namespace fcs::config {

struct Preset {
  std::filesystem::path file;
  std::string description;
  std::vector<std::string> params;  ///< FILE.KEY=VALUE, in the file's order (a later one wins)
};

/// `name_or_file`: a path to a preset file, or NAME for <config_dir>/presets/NAME.yaml.
std::filesystem::path presetPath(const std::string& name_or_file, const std::filesystem::path& config_dir);

/// Reads the preset at `file` and checks it against the config directory `config_dir` and
/// scenario: every params entry applied to every config file (loadFiles), as a node set's
/// params are. Throws ConfigError naming the preset file and "params[i]" of the entry at
/// fault (or the key of the preset file that is wrong: a missing, unknown or mistyped key).
Preset loadPreset(const std::filesystem::path& file, const std::filesystem::path& config_dir,
                  const std::string& scenario_name = "paper");

/// The entries of `preset` for the config files `files` (names of configFiles(), e.g.
/// nodeFiles(node)): a node takes the part of a preset its files hold.
std::vector<std::string> presetParamsFor(const Preset& preset, const std::vector<std::string>& files);

}  // namespace fcs::config
