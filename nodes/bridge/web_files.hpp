#pragma once
// What `GET /PATH` serves: files of the web directory (the dashboard; "/" is index.html),
// and the chart library Debian packages (libjs-dygraphs) under /js/dygraph.* from its system
// path, so the page works with no internet. Nothing outside those directories: a path with a
// ".." segment, a backslash or a NUL is refused, and a symlink that leads out is not followed.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace fcs::bridge {

struct WebFiles {
  std::filesystem::path web_dir;
  std::filesystem::path dygraphs_dir = "/usr/share/javascript/dygraphs";

  /// The file that `path` (decoded, starting with '/') names, or nullopt (404).
  std::optional<std::filesystem::path> resolve(std::string_view path) const;
};

/// The Content-Type of a file by its extension (application/octet-stream when unknown).
std::string_view contentType(const std::filesystem::path& file);

}  // namespace fcs::bridge
