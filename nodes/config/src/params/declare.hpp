#pragma once
// Short constructors of a declaration, one per type, and the files' declaration functions.
// A constructor takes the default as the core's value (in the file's unit: the declaration
// converts, e.g. rad2deg(c.surface_limit_rad)) and writes it as YAML: the core's
// initializer is the one place a default is written.
#include <string>
#include <vector>

#include "fcs/config/params.hpp"
#include "fcs/core/closed_loop.hpp"

namespace fcs::config {

/// A number as the shipped files write it: 15 significant digits, which undo a unit
/// conversion's rounding (rad2deg(deg2rad(25)) = 25.000000000000004 is written 25.0); ".0"
/// on a whole number; .inf for no limit.
std::string yamlNumber(double v);
/// "[a, b, c]".
std::string yamlVec3(const Vec3& v);

/// Degrees of a core value in rad; a core "no limit" value (`unlimited`, 1e9 in
/// CommandFilterConfig) becomes .inf, as the loader reads it back.
Vec3 degrees(const Vec3& rad, const Vec3& unlimited);
inline double degrees(double rad) { return rad2deg(rad); }

inline ParamDecl number(std::string name, std::string unit, Range range, double def, std::string doc) {
  return {std::move(name), ParamType::kNumber, std::move(unit), range, yamlNumber(def), std::move(doc), {}};
}
inline ParamDecl integer(std::string name, Range range, long long def, std::string doc) {
  return {std::move(name), ParamType::kInteger, "", range, std::to_string(def), std::move(doc), {}};
}
inline ParamDecl boolean(std::string name, bool def, std::string doc) {
  return {std::move(name), ParamType::kBool, "", {}, def ? "true" : "false", std::move(doc), {}};
}
/// `def`: the index of the default in `choices`.
inline ParamDecl choice(std::string name, std::vector<std::string> choices, std::size_t def, std::string doc) {
  std::string value = choices.at(def);
  return {std::move(name), ParamType::kChoice, "", {}, std::move(value), std::move(doc), std::move(choices)};
}
inline ParamDecl vec3(std::string name, std::string unit, Range range, const Vec3& def, std::string doc) {
  return {std::move(name), ParamType::kVec3, std::move(unit), range, yamlVec3(def), std::move(doc), {}};
}

/// Each reads its defaults from `d`, a default-constructed ClosedLoopConfig.
FileDecl airframeParams(const ClosedLoopConfig& d);
FileDecl actuatorParams(const ClosedLoopConfig& d);
FileDecl plantParams(const ClosedLoopConfig& d);
FileDecl noiseParams(const ClosedLoopConfig& d);
FileDecl ekfParams(const ClosedLoopConfig& d);
FileDecl controllerParams(const ClosedLoopConfig& d);
FileDecl failsafeParams(const ClosedLoopConfig& d);
FileDecl scenarioParams(const ClosedLoopConfig& d);

}  // namespace fcs::config
