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

std::filesystem::path defaultConfigDir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) {
    const fs::path installed = (exe.parent_path() / FCS_INSTALLED_CONFIG_RELDIR).lexically_normal();
    if (fs::is_directory(installed, ec)) return installed;
  }
  return fs::path(FCS_DEFAULT_CONFIG_DIR);
}

}  // namespace fcs::config
