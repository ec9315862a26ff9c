#pragma once
// The one declaration of each parameter of a config file (PX4's module.yaml is the model):
// name, type, unit, range, default and a one-line doc. The default is not written here: a
// declaration is bound to its member of the core's config struct and reads the default from
// the struct's initializer (in the file's unit), so it is written once, in core, where the
// component without any file (fcs_sim, the core tests) takes it too (Drake's way). The loader
// takes its type and range checks from the declarations; docs/parameters.md and the shipped
// config/*.yaml (with scenarios/paper.yaml) are generated from them (fcs_params_doc; tests
// keep the committed files equal to its output). It is a C++ table, compiled into the
// loader, so a node needs no file to know what a key may hold.
#include <limits>
#include <string>
#include <vector>

namespace fcs::config {

/// Allowed interval of a numeric value (bounds excluded when *_open). The default admits
/// every finite number; NaN is never inside.
struct Range {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = true, hi_open = true;

  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  /// "[lo, hi]", "(lo, hi]", ...; numbers with 10 significant digits.
  std::string str() const;
};
constexpr Range closed(double lo, double hi) { return {lo, hi, false, false}; }    // [lo, hi]
constexpr Range leftOpen(double lo, double hi) { return {lo, hi, true, false}; }   // (lo, hi]
constexpr Range openRange(double lo, double hi) { return {lo, hi, true, true}; }   // (lo, hi)
constexpr double kNoLimit = std::numeric_limits<double>::infinity();              // .inf in a file

enum class ParamType {
  kNumber,   ///< a number, in range
  kInteger,  ///< an integer, in range
  kBool,     ///< true or false
  kChoice,   ///< one of the choices
  kVec3,     ///< a sequence of 3 numbers, each in range
};

struct ParamDecl {
  std::string name;                  ///< dotted key path in the file, e.g. "filter1.wn_radps"
  ParamType type = ParamType::kNumber;
  std::string unit;                  ///< of the file's value; "" for a pure number
  Range range;                       ///< kNumber, kInteger, kVec3 (each element)
  std::string default_value;         ///< YAML, from the core's default (declare.hpp)
  std::string doc;                   ///< one line; a cross-key condition of the loader is said here
  std::vector<std::string> choices;  ///< kChoice
};

/// A key of a file that holds a list of entries (noise faults, scenario steps): a
/// structure, not a parameter, so the loader checks its entries by hand.
struct ListDecl {
  std::string name;                 ///< key in the file
  std::string doc;                  ///< one line: what an entry holds
  std::string default_value;        ///< YAML: "[]", or one "  - {...}" line per entry of the core's default
  std::vector<std::string> notes;   ///< comment lines above it in the generated file: how to write an entry
};

/// Comment lines above a map of the file in the generated file (what the keys under it share).
struct SectionNote {
  std::string map;  ///< dotted path of the map, e.g. "filter1"
  std::vector<std::string> lines;
};

struct FileDecl {
  std::string file;  ///< a name of configFiles() (load.hpp)
  std::string doc;   ///< one line: what the file configures
  std::vector<ParamDecl> params;
  std::vector<ListDecl> lists = {};  ///< every other key of the file
  std::vector<std::string> notes = {};       ///< the generated file's header below the doc: sources, readings
  std::vector<SectionNote> sections = {};
};

/// Every file of configFiles(), in its order. The loader still spells by hand what is
/// not a declared key: the entries of a list and the cross-key conditions.
const std::vector<FileDecl>& declaredFiles();

/// The declaration of `key` in `file`, nullptr when there is none.
const ParamDecl* findParam(const std::string& file, const std::string& key);

/// The file `f` with every declared default, as config/ ships it (fcs_params_doc --config-dir).
std::string shippedYaml(const FileDecl& f);

/// The type's name in the reference ("number", "integer", "boolean", "choice", "3 numbers").
const char* typeName(ParamType type);

}  // namespace fcs::config
