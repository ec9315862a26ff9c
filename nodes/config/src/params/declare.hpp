#pragma once
// Short constructors of a declaration, one per type, and the files' declaration functions.
#include <string>
#include <vector>

#include "fcs/config/params.hpp"

namespace fcs::config {

inline ParamDecl number(std::string name, std::string unit, Range range, std::string def, std::string doc) {
  return {std::move(name), ParamType::kNumber, std::move(unit), range, std::move(def), std::move(doc), {}};
}
inline ParamDecl integer(std::string name, Range range, std::string def, std::string doc) {
  return {std::move(name), ParamType::kInteger, "", range, std::move(def), std::move(doc), {}};
}
inline ParamDecl boolean(std::string name, std::string def, std::string doc) {
  return {std::move(name), ParamType::kBool, "", {}, std::move(def), std::move(doc), {}};
}
inline ParamDecl choice(std::string name, std::vector<std::string> choices, std::string def, std::string doc) {
  return {std::move(name), ParamType::kChoice, "", {}, std::move(def), std::move(doc), std::move(choices)};
}
inline ParamDecl vec3(std::string name, std::string unit, Range range, std::string def, std::string doc) {
  return {std::move(name), ParamType::kVec3, std::move(unit), range, std::move(def), std::move(doc), {}};
}

FileDecl airframeParams();
FileDecl actuatorParams();
FileDecl plantParams();
FileDecl noiseParams();
FileDecl ekfParams();
FileDecl controllerParams();
FileDecl failsafeParams();
FileDecl scenarioParams();

}  // namespace fcs::config
