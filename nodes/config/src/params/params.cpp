// The declared files, and lookups in them (fcs/config/params.hpp).
#include <iomanip>
#include <sstream>

#include "declare.hpp"

namespace fcs::config {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

}  // namespace

std::string Range::str() const { return (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]"); }

const std::vector<FileDecl>& declaredFiles() {
  static const std::vector<FileDecl> files = {airframeParams(),   actuatorParams(), plantParams(),
                                              noiseParams(),      ekfParams(),      controllerParams(),
                                              failsafeParams(),   scenarioParams()};
  return files;
}

const ParamDecl* findParam(const std::string& file, const std::string& key) {
  for (const FileDecl& f : declaredFiles())
    if (f.file == file)
      for (const ParamDecl& p : f.params)
        if (p.name == key) return &p;
  return nullptr;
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
