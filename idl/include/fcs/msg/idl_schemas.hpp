#pragma once
// The IDL text of every fcs topic type, self-contained (idl/*.idl preprocessed at build
// time: header.idl inlined, no #include/#ifndef/#pragma), as MCAP schemas of encoding
// "omgidl" carry it, so Foxglove and the other readers decode the CDR samples.
#include <string>
#include <vector>

namespace fcs::msg {

struct IdlSchema {
  const char* type;  ///< fully scoped: "fcs::msg::StateEstimate" (the schema name readers look up)
  const char* text;
};

/// One per topic type.
const std::vector<IdlSchema>& idlSchemas();

/// The schema of a type, or nullptr.
inline const IdlSchema* idlSchemaOf(const std::string& type) {
  for (const IdlSchema& s : idlSchemas())
    if (type == s.type) return &s;
  return nullptr;
}

}  // namespace fcs::msg
