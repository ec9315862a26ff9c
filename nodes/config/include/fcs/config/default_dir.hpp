#pragma once
// Default directories of the fcs executables: the config directory (the value of --config
// when it is not given), and any other shipped data directory (the bridge's page).
#include <filesystem>

namespace fcs::config {

/// <directory of the running executable>/`installed_reldir` when that directory exists
/// (`cmake --install` puts the shipped data there, relative to bin/); otherwise
/// `source_dir`, the source tree's copy the executable was built from (build-tree executables).
std::filesystem::path installedOrSource(const std::filesystem::path& installed_reldir,
                                        const std::filesystem::path& source_dir);

/// installedOrSource of config/: ../share/fcs/config next to the installed bin/, or the
/// source tree's config/.
std::filesystem::path defaultConfigDir();

}  // namespace fcs::config
