#pragma once
// ${NAME} in a node's arguments (docs/node-sets.md "Variables"): the one expander behind
// fcs_launch run (values filled in), compose (values as Compose interpolations) and check
// (the scenario a node is given).
#include <functional>
#include <optional>
#include <string>

#include "node_set.hpp"

namespace fcs::launch {

/// What ${NAME} stands for; `expands`: the text may name further ${...} (a vars: default
/// of ${set_dir}/...), false for text that is final (a Compose ${FCS_*} interpolation).
struct VarValue {
  std::string text;
  bool expands = true;
};

/// Gives NAME's value, nullopt when it has none (or throws an error of its own).
using VarLookup = std::function<std::optional<VarValue>(const std::string& name)>;

struct VarExpansion {
  const NodeSet& set;
  const NodeDecl& node;
  VarLookup lookup;
  /// Ends "names ${X}, which has no value: " in the error, e.g. "give fcs_launch --var X=VALUE".
  std::function<std::string(const std::string& name)> no_value_hint;
  /// Compose's syntax: every '$' outside ${NAME} is written "$$".
  bool escape_dollar = false;
};

/// TEXT with each ${NAME} replaced, values expanded in turn (64 deep at most). Throws
/// SetError at the node's line for a ${ without }, a name with no value, or vars that
/// name each other in a loop. `what` names the text in errors (e.g. "argument '...'").
std::string expandVars(const std::string& text, const VarExpansion& how, const std::string& what);

}  // namespace fcs::launch
