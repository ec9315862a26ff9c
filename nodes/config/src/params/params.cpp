// The declared files, lookups in them, and the shipped file written from a declaration
// (fcs/config/params.hpp).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "declare.hpp"

namespace fcs::config {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

std::vector<std::string> split(const std::string& dotted) {
  std::vector<std::string> parts;
  for (std::size_t from = 0;;) {
    const std::size_t dot = dotted.find('.', from);
    parts.push_back(dotted.substr(from, dot == std::string::npos ? std::string::npos : dot - from));
    if (dot == std::string::npos) return parts;
    from = dot + 1;
  }
}

std::string join(const std::vector<std::string>& parts, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += (i ? "." : "") + parts[i];
  return out;
}

/// `text` as "# " comment lines of at most kWidth columns, each starting at column `indent`.
constexpr std::size_t kWidth = 110;
std::string comment(const std::string& text, std::size_t indent) {
  std::string out, line;
  std::istringstream words(text);
  for (std::string w; words >> w;) {
    if (!line.empty() && indent + 2 + line.size() + 1 + w.size() > kWidth) {
      out += std::string(indent, ' ') + "# " + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  return out + std::string(indent, ' ') + "# " + line + "\n";
}

/// "key: value", its doc as a comment from column kDocColumn (or after it), wrapped there.
constexpr std::size_t kDocColumn = 28;
std::string keyLine(const std::string& key_value, const std::string& doc) {
  const std::size_t column = std::max(kDocColumn, key_value.size() + 2);
  const std::string wrapped = comment(doc, column);  // every line indented to the doc column
  return key_value + wrapped.substr(key_value.size());
}

const SectionNote* sectionOf(const FileDecl& f, const std::string& map) {
  for (const SectionNote& s : f.sections)
    if (s.map == map) return &s;
  return nullptr;
}

}  // namespace

std::string yamlNumber(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::isnan(v)) throw std::logic_error("config: a declared default is NaN");
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 15);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // a number, not an integer, in the file
  return s;
}

std::string yamlVec3(const Vec3& v) {
  return "[" + yamlNumber(v[0]) + ", " + yamlNumber(v[1]) + ", " + yamlNumber(v[2]) + "]";
}

Vec3 degrees(const Vec3& rad, const Vec3& unlimited) {
  Vec3 deg;
  for (int i = 0; i < 3; ++i)
    deg[i] = rad[i] >= unlimited[i] ? std::numeric_limits<double>::infinity() : rad2deg(rad[i]);
  return deg;
}

std::string Range::str() const { return (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]"); }

const std::vector<FileDecl>& declaredFiles() {
  static const ClosedLoopConfig d;  // the core's defaults
  static const std::vector<FileDecl> files = {airframeParams(d), actuatorParams(d), plantParams(d),
                                              noiseParams(d),    ekfParams(d),      controllerParams(d),
                                              failsafeParams(d), scenarioParams(d)};
  return files;
}

const ParamDecl* findParam(const std::string& file, const std::string& key) {
  for (const FileDecl& f : declaredFiles())
    if (f.file == file)
      for (const ParamDecl& p : f.params)
        if (p.name == key) return &p;
  return nullptr;
}

std::string shippedYaml(const FileDecl& f) {
  std::string out = "# Generated from nodes/config/src/params/" + f.file +
                    ".cpp by fcs_params_doc --config-dir (docs/parameters.md); do not edit.\n";
  out += comment(std::string(1, static_cast<char>(std::toupper(static_cast<unsigned char>(f.doc[0])))) +
                     f.doc.substr(1) + ".",
                 0);
  for (const std::string& line : f.notes) out += "# " + line + "\n";
  std::vector<std::string> open;    // the maps the current key is in
  std::vector<std::string> closed;  // maps already left: a map's keys must be declared together
  for (const ParamDecl& p : f.params) {
    const std::vector<std::string> parts = split(p.name);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    for (std::size_t i = common; i < open.size(); ++i) closed.push_back(join(open, i + 1));
    open.resize(common);
    for (std::size_t i = common; i + 1 < parts.size(); ++i) {
      const std::string map = join(parts, i + 1);
      if (std::find(closed.begin(), closed.end(), map) != closed.end())
        throw std::logic_error("config: " + f.file + "." + p.name + " is declared apart from the other keys of " + map);
      if (const SectionNote* s = sectionOf(f, map))
        for (const std::string& line : s->lines) out += std::string(2 * i, ' ') + "# " + line + "\n";
      out += std::string(2 * i, ' ') + parts[i] + ":\n";
      open.push_back(parts[i]);
    }
    out += keyLine(std::string(2 * open.size(), ' ') + parts.back() + ": " + p.default_value, p.doc);
  }
  for (const ListDecl& l : f.lists) {
    for (const std::string& line : l.notes) out += "# " + line + "\n";
    out += l.name + (l.default_value.rfind("  -", 0) == 0 ? ":\n" : ": ") + l.default_value + "\n";
  }
  return out;
}

const char* typeName(ParamType type) {
  switch (type) {
    case ParamType::kNumber: return "number";
    case ParamType::kInteger: return "integer";
    case ParamType::kBool: return "boolean";
    case ParamType::kChoice: return "choice";
    case ParamType::kVec3: return "3 numbers";
  }
  return "?";
}

}  // namespace fcs::config
