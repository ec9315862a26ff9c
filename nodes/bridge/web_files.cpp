#include "web_files.hpp"

#include <algorithm>
#include <system_error>

namespace fcs::bridge {

namespace fs = std::filesystem;

namespace {

/// root/relative if it is a regular file inside root once symlinks are resolved.
std::optional<fs::path> inside(const fs::path& root, const fs::path& relative) {
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path file = fs::canonical(base / relative, ec);
  if (ec || !fs::is_regular_file(file, ec)) return std::nullopt;
  const auto mismatch = std::mismatch(base.begin(), base.end(), file.begin(), file.end());
  if (mismatch.first != base.end()) return std::nullopt;
  return file;
}

}  // namespace

std::optional<fs::path> WebFiles::resolve(std::string_view path) const {
  if (path.empty() || path.front() != '/') return std::nullopt;
  if (path.find('\\') != std::string_view::npos || path.find('\0') != std::string_view::npos) return std::nullopt;
  const fs::path relative = fs::path(std::string(path.substr(1))).lexically_normal();
  for (const fs::path& part : fs::path(std::string(path.substr(1))))
    if (part == "..") return std::nullopt;
  if (path == "/") return inside(web_dir, "index.html");
  constexpr std::string_view kLibrary = "/js/dygraph.";  // dygraph.min.js, dygraph.css, ...
  if (path.substr(0, kLibrary.size()) == kLibrary && path.find('/', 1) == 3 && path.find('/', 4) == std::string_view::npos)
    return inside(dygraphs_dir, fs::path(std::string(path.substr(4))));
  if (path.back() == '/') return inside(web_dir, relative / "index.html");
  return inside(web_dir, relative);
}

std::string_view contentType(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".txt") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace fcs::bridge
