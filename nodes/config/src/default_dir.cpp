#include "fcs/config/default_dir.hpp"

#include <system_error>

// Both set by nodes/config/CMakeLists.txt.
#ifndef FCS_DEFAULT_CONFIG_DIR
#error "FCS_DEFAULT_CONFIG_DIR (the source tree's config/) must be defined"
#endif
#ifndef FCS_INSTALLED_CONFIG_RELDIR
#error "FCS_INSTALLED_CONFIG_RELDIR (installed config relative to the installed bin/) must be defined"
#endif

namespace fcs::config {

std::filesystem::path installedOrSource(const std::filesystem::path& installed_reldir,
                                        const std::filesystem::path& source_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) {
    const fs::path installed = (exe.parent_path() / installed_reldir).lexically_normal();
    if (fs::is_directory(installed, ec)) return installed;
  }
  return source_dir;
}

std::filesystem::path defaultConfigDir() { return installedOrSource(FCS_INSTALLED_CONFIG_RELDIR, FCS_DEFAULT_CONFIG_DIR); }

}  // namespace fcs::config
