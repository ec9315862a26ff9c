#pragma once
// An HTTP request target ("/js/app.js", "/?encoding=json&token=T") split into its path and
// query parameters, percent-decoded (Boost 1.74 has no Boost.URL; Beast hands the target
// over as it came).
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace fcs::bridge {

struct RequestTarget {
  std::string path;                           ///< decoded, always starting with '/'
  std::map<std::string, std::string> query;  ///< decoded; a repeated key keeps its last value
};

/// nullopt when the target is not an origin-form path or holds a bad percent escape.
std::optional<RequestTarget> parseTarget(std::string_view target);

}  // namespace fcs::bridge
