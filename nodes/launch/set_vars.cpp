#include "set_vars.hpp"

namespace fcs::launch {
namespace {

void expandInto(const std::string& text, const VarExpansion& how, const std::string& what, int depth,
                std::string& out) {
  const auto fail = [&](const std::string& why) {
    throw SetError(how.set.file, how.node.line, "node " + how.node.name + ": " + what + ": " + why);
  };
  if (depth > 64) fail("the vars name each other in a loop");
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 2, "${") != 0) {
      out += how.escape_dollar && text[i] == '$' ? "$$" : std::string(1, text[i]);
      ++i;
      continue;
    }
    const std::size_t end = text.find('}', i);
    if (end == std::string::npos) fail("${ without }");
    const std::string name = text.substr(i + 2, end - i - 2);
    const std::optional<VarValue> value = how.lookup(name);
    if (!value) fail("names ${" + name + "}, which has no value: " + how.no_value_hint(name));
    if (value->expands)
      expandInto(value->text, how, what, depth + 1, out);
    else
      out += value->text;
    i = end + 1;
  }
}

}  // namespace

std::string expandVars(const std::string& text, const VarExpansion& how, const std::string& what) {
  std::string out;
  expandInto(text, how, what, 0, out);
  return out;
}

}  // namespace fcs::launch
