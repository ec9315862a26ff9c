#pragma once
// Message fields as JSON, for every tool that shows samples as JSON (fcs_echo --json, the
// JSON channels of fcs_bridge): one flat object whose keys are the generated table's names
// in its order ("header.seq", "x[6]", "delta_cmd_rad[0]"; fcs/msg/fields.hpp), so a field
// added to an IDL appears with no change here. Values: booleans true/false, enums by their
// IDL enumerator name, integers exact, doubles shortest round trip (nlohmann's to_chars),
// NaN and infinities null (JSON cannot spell them), strings as they are. The header needs
// nlohmann_json (link nlohmann_json::nlohmann_json).
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>

#include "fcs/msg/fields.hpp"

namespace fcs::runtime {

namespace field_json_detail {
template <class T>
struct IsFixedString : std::false_type {};
template <std::size_t N>
struct IsFixedString<eprosima::fastrtps::fixed_string<N>> : std::true_type {};
}  // namespace field_json_detail

/// One field value as JSON (see the top of this file).
template <class T>
nlohmann::ordered_json fieldJson(const T& v) {
  if constexpr (std::is_enum_v<T>) {
    const char* name = msg::enumeratorName(v);
    // A value outside the enum (a newer writer's) stays visible as its number.
    return name ? nlohmann::ordered_json(name) : nlohmann::ordered_json(static_cast<long long>(v));
  } else if constexpr (field_json_detail::IsFixedString<T>::value) {
    return v.to_string();
  } else if constexpr (std::is_same_v<T, char>) {
    return static_cast<int>(v);
  } else if constexpr (std::is_floating_point_v<T>) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  } else {
    return v;  // bool, integers, std::string
  }
}

/// The sample as one flat JSON object keyed by the field table, in its order.
template <class Msg>
nlohmann::ordered_json toJson(const Msg& m) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  msg::visitFields(m, [&](const msg::fields::Field& f, const auto& value) { out[f.name] = fieldJson(value); });
  return out;
}

/// toJson(m) as compact text (bytes that are not UTF-8, which no fcs string should hold,
/// become U+FFFD rather than an exception).
template <class Msg>
std::string toJsonText(const Msg& m) {
  return toJson(m).dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

/// The JSON Schema (draft 2020-12) of toJson's objects for Msg: every field a required
/// property, typed by its kind (enums list their enumerators; reals may be null), with the
/// unit and IDL type as its description.
template <class Msg>
nlohmann::ordered_json jsonSchema() {
  nlohmann::ordered_json properties = nlohmann::ordered_json::object();
  nlohmann::ordered_json required = nlohmann::ordered_json::array();
  const Msg sample{};
  msg::visitFields(sample, [&](const msg::fields::Field& f, const auto& value) {
    using T = std::decay_t<decltype(value)>;
    nlohmann::ordered_json p;
    if constexpr (std::is_enum_v<T>) {
      p["type"] = "string";
      nlohmann::ordered_json names = nlohmann::ordered_json::array();
      for (std::size_t i = 0; i < msg::enumeratorCount<T>(); ++i) names.push_back(msg::enumeratorName(static_cast<T>(i)));
      p["enum"] = names;
    } else if constexpr (std::is_same_v<T, bool>) {
      p["type"] = "boolean";
    } else if constexpr (std::is_floating_point_v<T>) {
      p["type"] = nlohmann::ordered_json::array({"number", "null"});
    } else if constexpr (std::is_integral_v<T>) {
      p["type"] = "integer";
    } else {
      p["type"] = "string";
    }
    p["description"] = std::string(f.type) + (*f.unit ? std::string(" [") + f.unit + "]" : std::string());
    properties[f.name] = std::move(p);
    required.push_back(f.name);
  });
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", msg::TypeInfo<Msg>::kName},
          {"type", "object"},
          {"properties", std::move(properties)},
          {"required", std::move(required)},
          {"additionalProperties", false}};
}

}  // namespace fcs::runtime
