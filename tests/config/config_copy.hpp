#pragma once
// A private copy of the shipped config/ for a test to break, and key-path helpers.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

inline const fs::path kShipped = fs::path(FCS_SOURCE_DIR) / "config";

/// A private copy of the shipped config directory under the temp dir.
class ConfigCopy {
 public:
  ConfigCopy() {
    static int counter = 0;
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() /
           ("fcs_config_" + test + "_" + std::to_string(std::random_device{}()) + "_" + std::to_string(counter++));
    fs::copy(kShipped, dir_, fs::copy_options::recursive);
  }
  ~ConfigCopy() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  ConfigCopy(const ConfigCopy&) = delete;
  ConfigCopy& operator=(const ConfigCopy&) = delete;

  const fs::path& dir() const { return dir_; }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }
  void write(const std::string& name, const YAML::Node& doc) const {
    YAML::Emitter out;
    out << doc;
    write(name, std::string(out.c_str()) + "\n");
  }
  void restore(const std::string& name) const {
    fs::copy_file(kShipped / name, dir_ / name, fs::copy_options::overwrite_existing);
  }
  /// Replaces the first occurrence of `from` in a file with `to`.
  void replace(const std::string& name, const std::string& from, const std::string& to) const {
    std::ifstream in(dir_ / name);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos) << "'" << from << "' not in " << name;
    write(name, text.replace(pos, from.size(), to));
  }
  /// Sets the value at a dotted key path (as in ConfigError::key) to a YAML snippet.
  void set(const std::string& name, const std::string& path, const std::string& yaml) const;

 private:
  fs::path dir_;
};

/// The node at a dotted key path such as "filter1.wn_radps" or "steps[2].channel".
inline YAML::Node at(YAML::Node n, const std::string& path) {
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    const auto bracket = part.find('[');
    n.reset(n[part.substr(0, bracket)]);  // reset rebinds; '=' would overwrite the tree
    if (bracket != std::string::npos) n.reset(n[std::stoul(part.substr(bracket + 1))]);
  }
  return n;
}

inline void ConfigCopy::set(const std::string& name, const std::string& path, const std::string& yaml) const {
  YAML::Node doc = YAML::LoadFile((kShipped / name).string());
  YAML::Node target = at(doc, path);
  target = YAML::Load(yaml);  // '=' on a bound node replaces its value in the tree
  write(name, doc);
}
