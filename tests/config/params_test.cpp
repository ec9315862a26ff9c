// The parameter declarations (fcs/config/params.hpp) are the one source: each default is
// read from the core's config struct, the shipped config/*.yaml is generated from them
// (test parameters_generated keeps the committed files equal), and here: a shipped file
// holds exactly the declared keys (and lists) with the declared defaults, each default in its
// range (ShippedConfigEqualsSpecDefaults in load_test.cpp loads the shipped files back and
// compares them with the core's defaults: exactly, or within 1e-12 relative for values the
// loader converts from degrees). The other scenarios differ by design: each holds the declared
// keys within range.
#include "fcs/config/params.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "config_copy.hpp"
#include "fcs/config/load.hpp"

namespace {

using fcs::config::FileDecl;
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

bool isList(const FileDecl& f, const std::string& key) {
  for (const fcs::config::ListDecl& l : f.lists)
    if (l.name == key) return true;
  return false;
}

/// `v` is a value `p` allows: of its type, in its range or one of its choices.
void expectAllowed(const YAML::Node& v, const ParamDecl& p, const std::string& where) {
  switch (p.type) {
    case ParamType::kVec3:
      ASSERT_TRUE(v.IsSequence() && v.size() == 3) << where;
      for (std::size_t i = 0; i < 3; ++i)
        EXPECT_TRUE(p.range.contains(v[i].as<double>())) << where << "[" << i << "] outside " << p.range.str();
      break;
    case ParamType::kInteger:
      EXPECT_EQ(std::floor(v.as<double>()), v.as<double>()) << where << " is not an integer";
      [[fallthrough]];
    case ParamType::kNumber:
      EXPECT_TRUE(p.range.contains(v.as<double>())) << where << " outside " << p.range.str();
      break;
    case ParamType::kBool: v.as<bool>(); break;  // throws when not a boolean
    case ParamType::kChoice:
      EXPECT_NE(std::find(p.choices.begin(), p.choices.end(), v.Scalar()), p.choices.end()) << where;
      break;
  }
}

/// `shipped` and `declared` are the same value of `p`'s type.
void expectEqual(const YAML::Node& shipped, const YAML::Node& declared, const ParamDecl& p, const std::string& where) {
  switch (p.type) {
    case ParamType::kVec3:
      ASSERT_TRUE(shipped.IsSequence() && shipped.size() == 3) << where;
      for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(shipped[i].as<double>(), declared[i].as<double>()) << where;
      break;
    case ParamType::kNumber:
    case ParamType::kInteger: EXPECT_EQ(shipped.as<double>(), declared.as<double>()) << where; break;
    case ParamType::kBool: EXPECT_EQ(shipped.as<bool>(), declared.as<bool>()) << where; break;
    case ParamType::kChoice: EXPECT_EQ(shipped.Scalar(), declared.Scalar()) << where; break;
  }
}

/// The shipped `file` holds exactly the keys and lists of `f`, each value allowed and,
/// with `holds_defaults`, equal to the declared default.
void expectFile(const FileDecl& f, const fs::path& file, bool holds_defaults) {
  const std::string name = file.lexically_relative(kShipped).string();
  const YAML::Node doc = YAML::LoadFile(file.string());
  std::vector<std::string> keys;
  leaves(doc, "", keys);
  for (const std::string& key : keys)
    EXPECT_TRUE(fcs::config::findParam(f.file, key) || isList(f, key)) << name << " " << key << " is not declared";
  EXPECT_EQ(keys.size(), f.params.size() + f.lists.size()) << name;
  for (const fcs::config::ListDecl& l : f.lists)
    EXPECT_TRUE(doc[l.name].IsSequence()) << name << " lacks the list " << l.name;
  for (const ParamDecl& p : f.params) {
    YAML::Node shipped = doc;
    for (std::size_t from = 0, dot = 0; dot != std::string::npos; from = dot + 1) {
      dot = p.name.find('.', from);
      shipped.reset(shipped[p.name.substr(from, dot == std::string::npos ? dot : dot - from)]);
    }
    ASSERT_TRUE(shipped.IsDefined()) << name << " lacks the declared " << p.name;
    expectAllowed(shipped, p, name + " " + p.name);
    if (holds_defaults) expectEqual(shipped, YAML::Load(p.default_value), p, name + " " + p.name);
  }
}

/// The shipped file of a declaration: the scenario's defaults are the paper scenario's.
fs::path shippedFile(const FileDecl& f) {
  return f.file == "scenario" ? kShipped / "scenarios" / "paper.yaml" : kShipped / (f.file + ".yaml");
}

const FileDecl& declaration(const std::string& file) {
  for (const FileDecl& f : fcs::config::declaredFiles())
    if (f.file == file) return f;
  throw std::logic_error(file + " is not declared");
}

TEST(ParamDeclarations, EveryConfigFileIsDeclared) {
  std::vector<std::string> declared;
  for (const FileDecl& f : fcs::config::declaredFiles()) declared.push_back(f.file);
  EXPECT_EQ(declared, fcs::config::configFiles());
}

TEST(ParamDeclarations, DefaultsAreAllowedAndEveryKeyIsDocumented) {
  for (const FileDecl& f : fcs::config::declaredFiles()) {
    for (const ParamDecl& p : f.params) {
      EXPECT_FALSE(p.doc.empty()) << f.file << " " << p.name;
      expectAllowed(YAML::Load(p.default_value), p, f.file + " default of " + p.name);
    }
    for (const fcs::config::ListDecl& l : f.lists) EXPECT_FALSE(l.doc.empty()) << f.file << " " << l.name;
  }
}

TEST(ParamDeclarations, ShippedFilesHoldTheDeclaredKeysWithTheirDefaults) {
  for (const FileDecl& f : fcs::config::declaredFiles()) expectFile(f, shippedFile(f), true);
}

TEST(ParamDeclarations, EveryShippedScenarioHoldsTheDeclaredKeysWithinRange) {
  const std::vector<std::string> names = fcs::config::availableScenarios(kShipped);
  ASSERT_GT(names.size(), 1u);
  for (const std::string& s : names) expectFile(declaration("scenario"), kShipped / "scenarios" / (s + ".yaml"), false);
}

}  // namespace
