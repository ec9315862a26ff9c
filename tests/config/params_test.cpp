// The parameter declarations (fcs/config/params.hpp) are the one source: the shipped
// config/*.yaml holds exactly the declared keys (and lists) with the declared defaults (and
// ShippedConfigEqualsSpecDefaults in load_test.cpp keeps the core's C++ defaults equal
// to the shipped files, so to the declarations), and each default is in its range.
#include "fcs/config/params.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "config_copy.hpp"

namespace {

using fcs::config::ParamDecl;
using fcs::config::ParamType;

/// Dotted paths of the leaves (non-map values) of a file.
void leaves(const YAML::Node& n, const std::string& path, std::vector<std::string>& out) {
  if (!n.IsMap()) {
    out.push_back(path);
    return;
  }
  for (const auto& kv : n) leaves(kv.second, path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar(), out);
}

bool isList(const fcs::config::FileDecl& f, const std::string& key) {
  for (const fcs::config::ListDecl& l : f.lists)
    if (l.name == key) return true;
  return false;
}

void expectSame(const YAML::Node& shipped, const YAML::Node& declared, const ParamDecl& p) {
  switch (p.type) {
    case ParamType::kVec3:
      ASSERT_TRUE(shipped.IsSequence() && shipped.size() == 3) << p.name;
      ASSERT_TRUE(declared.IsSequence() && declared.size() == 3) << p.name;
      for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(shipped[i].as<double>(), declared[i].as<double>()) << p.name << "[" << i << "]";
        EXPECT_TRUE(p.range.contains(declared[i].as<double>())) << p.name << " default outside " << p.range.str();
      }
      break;
    case ParamType::kNumber:
    case ParamType::kInteger:
      EXPECT_EQ(shipped.as<double>(), declared.as<double>()) << p.name;
      EXPECT_TRUE(p.range.contains(declared.as<double>())) << p.name << " default outside " << p.range.str();
      break;
    case ParamType::kBool: EXPECT_EQ(shipped.as<bool>(), declared.as<bool>()) << p.name; break;
    case ParamType::kChoice:
      EXPECT_EQ(shipped.Scalar(), declared.Scalar()) << p.name;
      EXPECT_NE(std::find(p.choices.begin(), p.choices.end(), declared.Scalar()), p.choices.end()) << p.name;
      break;
  }
}

TEST(ParamDeclarations, ShippedFilesHoldTheDeclaredKeysWithTheirDefaults) {
  ASSERT_FALSE(fcs::config::declaredFiles().empty());
  for (const fcs::config::FileDecl& f : fcs::config::declaredFiles()) {
    const YAML::Node doc = YAML::LoadFile((kShipped / (f.file + ".yaml")).string());
    std::vector<std::string> keys;
    leaves(doc, "", keys);
    for (const std::string& key : keys)
      EXPECT_TRUE(fcs::config::findParam(f.file, key) || isList(f, key))
          << f.file << ".yaml " << key << " is not declared";
    EXPECT_EQ(keys.size(), f.params.size() + f.lists.size()) << f.file;
    for (const fcs::config::ListDecl& l : f.lists) {
      EXPECT_TRUE(doc[l.name].IsSequence()) << f.file << ".yaml lacks the list " << l.name;
      EXPECT_FALSE(l.doc.empty()) << l.name;
    }
    for (const ParamDecl& p : f.params) {
      YAML::Node shipped = doc;
      for (std::size_t from = 0, dot = 0; dot != std::string::npos; from = dot + 1) {
        dot = p.name.find('.', from);
        shipped.reset(shipped[p.name.substr(from, dot == std::string::npos ? dot : dot - from)]);
      }
      ASSERT_TRUE(shipped.IsDefined()) << f.file << ".yaml lacks the declared " << p.name;
      expectSame(shipped, YAML::Load(p.default_value), p);
      EXPECT_FALSE(p.doc.empty()) << p.name;
    }
  }
}

}  // namespace
