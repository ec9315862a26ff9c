#include "fcs/config/preset.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>

#include "fcs/config/load.hpp"

namespace fcs::config {

namespace fs = std::filesystem;

fs::path presetPath(const std::string& name_or_file, const fs::path& config_dir) {
  // A bare name (no directory, no extension) is one of the shipped presets.
  const fs::path p(name_or_file);
  if (!p.has_parent_path() && !p.has_extension()) return config_dir / "presets" / (name_or_file + ".yaml");
  return p;
}

Preset loadPreset(const fs::path& file, const fs::path& config_dir, const std::string& scenario_name) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!fs::is_regular_file(file) || !in)
    throw ConfigError(name, "", "cannot open preset file (missing or unreadable; a preset is a path or the NAME of " +
                                    (config_dir / "presets" / "NAME.yaml").string() + ")");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, "", "YAML error: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(name, "", "a preset is a map with keys description and params");
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key != "description" && key != "params")
      throw ConfigError(name, key, "unknown key; allowed keys: description, params");
  }
  Preset p;
  p.file = file;
  const YAML::Node description = root["description"], params = root["params"];
  if (!description || !description.IsScalar())
    throw ConfigError(name, "description", "required: a text saying what the preset is for and what it costs");
  p.description = description.Scalar();
  if (!params || !params.IsSequence() || params.size() == 0)
    throw ConfigError(name, "params", "required: a non-empty sequence of FILE.KEY=VALUE overrides");
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (!params[i].IsScalar())
      throw ConfigError(name, "params[" + std::to_string(i) + "]", "must be a FILE.KEY=VALUE text (quote it)");
    p.params.push_back(params[i].Scalar());
  }
  // Every entry against every file: the loader's own checks, then the entry at fault named.
  try {
    loadFiles(config_dir, scenario_name, configFiles(), p.params);
  } catch (const ConfigError& e) {
    const auto at = std::find(p.params.begin(), p.params.end(), e.param);
    if (at == p.params.end()) throw;  // the config directory itself is bad: that error as it is
    const std::string entry = "params[" + std::to_string(at - p.params.begin()) + "]";
    throw ConfigError(name, entry,
                      "'" + e.param + "': " + (e.file.empty() ? "" : e.file + ": ") + (e.key.empty() ? "" : e.key + ": ") +
                          e.reason);
  }
  return p;
}

std::vector<std::string> presetParamsFor(const Preset& preset, const std::vector<std::string>& files) {
  std::vector<std::string> mine;
  for (const std::string& entry : preset.params) {
    const std::string file = entry.substr(0, entry.find('.'));
    if (std::find(files.begin(), files.end(), file) != files.end()) mine.push_back(entry);
  }
  return mine;
}

}  // namespace fcs::config
