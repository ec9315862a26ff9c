#pragma once
// Default config directory of the fcs executables (the value of --config when
// it is not given).
#include <filesystem>

namespace fcs::config {

/// <directory of the running executable>/../share/fcs/config (the installed
/// config, `cmake --install` puts it there next to bin/) when that directory
/// exists; otherwise the config/ directory of the source tree the library was
/// built from (build-tree executables).
std::filesystem::path defaultConfigDir();

}  // namespace fcs::config
