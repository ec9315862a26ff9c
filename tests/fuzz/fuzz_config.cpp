// libFuzzer target of the config loader. At start the shipped config directory
// is copied once to a temporary directory, and every *.yaml file in it that
// loadConfig reads is found by probing (so a new config file is fuzzed without
// a code change). Each input: the first byte picks the file, the rest becomes
// its content, then loadConfig runs (a scenario file: with that scenario).
// Allowed outcomes: success, with the invariants of a valid config, or
// fcs::config::ConfigError. Anything else (another exception, a crash, a leak,
// UB) is a finding.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "config_invariants.hpp"
#include "fcs/config/load.hpp"

namespace {

namespace fs = std::filesystem;

struct ConfigFile {
  fs::path path;
  std::string original;
  std::string scenario;  ///< loadConfig's scenario argument that reads this file
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "fuzz_config: cannot write %s\n", p.c_str());
    std::abort();
  }
}

void spit(const fs::path& p, const std::string& s) {
  spit(p, reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_config: FINDING: %s\n", what.c_str());
  std::abort();
}

/// Does loadConfig(dir, scenario) read `file`? Corrupted, it must then fail naming it.
bool readByLoader(const fs::path& dir, const ConfigFile& f) {
  spit(f.path, std::string("[unterminated"));
  bool read = false;
  try {
    fcs::config::loadConfig(dir, f.scenario);
  } catch (const fcs::config::ConfigError& e) {
    std::error_code ec;
    read = fs::equivalent(fs::path(e.file), f.path, ec);
  }
  spit(f.path, f.original);
  return read;
}

struct Setup;
Setup* g_setup = nullptr;

struct Setup {
  fs::path dir;
  std::vector<ConfigFile> files;
  std::size_t dirty = SIZE_MAX;  ///< index of the file that holds the last input

  Setup() {
    const char* env = std::getenv("FCS_FUZZ_CONFIG_DIR");
    const fs::path shipped = env ? fs::path(env) : fs::path(FCS_CONFIG_DIR);
    std::string tmpl = (fs::temp_directory_path() / "fcs_fuzz_config.XXXXXX").string();
    if (!mkdtemp(tmpl.data())) finding("mkdtemp failed");
    dir = tmpl;
    fs::copy(shipped, dir, fs::copy_options::recursive);
    g_setup = this;
    std::atexit([] { cleanup(); });
    try {
      fcs::config::loadConfig(dir);
    } catch (const std::exception& e) {
      finding(std::string("the shipped config does not load: ") + e.what());
    }
    std::vector<fs::path> candidates;
    for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".yaml") candidates.push_back(e.path());
    std::sort(candidates.begin(), candidates.end());
    for (const fs::path& p : candidates) {
      ConfigFile f{p, slurp(p), p.parent_path().filename() == "scenarios" ? p.stem().string() : "paper"};
      const std::string rel = fs::relative(p, dir).string();
      if (readByLoader(dir, f)) {
        files.push_back(std::move(f));
        std::fprintf(stderr, "fuzz_config: fuzzing %s (scenario %s)\n", rel.c_str(), files.back().scenario.c_str());
      } else {
        std::fprintf(stderr, "fuzz_config: %s is not read by loadConfig, not fuzzed\n", rel.c_str());
      }
    }
    if (files.empty()) finding("no config file is read by loadConfig");
  }

  static void cleanup();
};

void Setup::cleanup() {
  if (!g_setup) return;
  std::error_code ec;
  fs::remove_all(g_setup->dir, ec);
}

/// FCS_FUZZ_WRITE_SEEDS=DIR: one seed per fuzzed file (its selector byte, then the
/// shipped content), so the seeds follow config/ (run_fuzz.cmake asks for them).
void writeSeeds(const Setup& setup, const char* out_dir) {
  for (std::size_t i = 0; i < setup.files.size(); ++i) {
    const ConfigFile& f = setup.files[i];
    std::string seed(1, static_cast<char>(i));
    seed += f.original;
    std::string name = fs::relative(f.path, setup.dir).string();
    std::replace(name.begin(), name.end(), '/', '_');
    spit(fs::path(out_dir) / ("shipped_" + name), seed);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_setup = new Setup();  // lives until exit; cleanup() removes its directory
  if (const char* out = std::getenv("FCS_FUZZ_WRITE_SEEDS")) writeSeeds(*g_setup, out);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Setup& setup = *g_setup;
  if (size == 0) return 0;
  const std::size_t index = data[0] % setup.files.size();
  const ConfigFile& f = setup.files[index];
  if (setup.dirty != SIZE_MAX && setup.dirty != index) spit(setup.files[setup.dirty].path, setup.files[setup.dirty].original);
  spit(f.path, data + 1, size - 1);
  setup.dirty = index;
  try {
    const fcs::ClosedLoopConfig c = fcs::config::loadConfig(setup.dir, f.scenario);
    const std::string broken = fcs::fuzz::brokenInvariant(c);
    if (!broken.empty()) finding("loadConfig accepted " + f.path.filename().string() + " but " + broken);
  } catch (const fcs::config::ConfigError& e) {
    if (e.file.empty() || e.reason.empty()) finding(std::string("ConfigError without file or reason: ") + e.what());
  } catch (const std::exception& e) {
    finding(std::string("loadConfig threw something else than ConfigError: ") + e.what());
  } catch (...) {
    finding("loadConfig threw a non-std exception");
  }
  return 0;
}
