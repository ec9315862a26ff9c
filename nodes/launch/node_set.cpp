#include "node_set.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "fcs/config/load.hpp"
#include "fcs/runtime/topics.hpp"
#include "set_vars.hpp"

namespace fcs::launch {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kSetKeys{"set", "description", "vars", "nodes", "external", "identities_only"};
const std::vector<std::string> kNodeKeys{"name",      "exe",        "args",        "role",    "source", "when", "restart",
                                         "publishes", "subscribes", "fcs_options", "standby", "params"};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

int lineOf(const YAML::Node& n) { return n.Mark().line + 1; }

const runtime::TopicInfo* topicInfo(const std::string& name) {
  for (const runtime::TopicInfo& t : runtime::kTopicTable)
    if (name == t.name) return &t;
  return nullptr;
}

std::string topicNames() {
  std::vector<std::string> names;
  for (const runtime::TopicInfo& t : runtime::kTopicTable) names.emplace_back(t.name);
  return joined(names);
}

class Parser {
 public:
  explicit Parser(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const { throw SetError(file_, lineOf(at), what); }

  void keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& where) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        fail(kv.first, "unknown key '" + key + "' in " + where + " (allowed: " + joined(allowed) + ")");
    }
  }

  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + ": expected a string");
    return n.as<std::string>();
  }

  bool flag(const YAML::Node& n, const std::string& what) const {
    const std::string v = n.IsScalar() ? n.as<std::string>() : "";
    if (v != "true" && v != "false") fail(n, what + ": allowed true or false");
    return v == "true";
  }

  std::vector<std::string> list(const YAML::Node& n, const std::string& what) const {
    if (!n) return {};
    if (!n.IsSequence()) fail(n, what + ": expected a list, e.g. [a, b]");
    std::vector<std::string> out;
    for (const YAML::Node& x : n) out.push_back(text(x, what));
    return out;
  }

  std::vector<std::string> topics(const YAML::Node& n, const std::string& what) const {
    std::vector<std::string> out = list(n, what);
    for (std::size_t i = 0; i < out.size(); ++i)
      if (!topicInfo(out[i])) fail(n[i], what + ": unknown topic '" + out[i] + "' (allowed: " + topicNames() + ")");
    return out;
  }

  NodeDecl node(const YAML::Node& n) const {
    if (!n.IsMap()) fail(n, "a node: expected a map with at least name");
    if (!n["name"]) fail(n, "a node without a name (its participant name and its name on fcs/health)");
    NodeDecl d;
    d.line = lineOf(n);
    d.name = text(n["name"], "name");
    const std::string where = "node " + d.name;
    keys(n, kNodeKeys, where);
    if (d.name.empty() || d.name.size() > 32 ||
        d.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      fail(n["name"], where + ": bad name: allowed 1 to 32 lower-case letters, digits or '_' (fcs/health's node field)");
    d.exe = n["exe"] ? text(n["exe"], where + " exe") : d.name;
    d.args = list(n["args"], where + " args");
    if (n["role"]) {
      const std::string role = text(n["role"], where + " role");
      if (role != "flight" && role != "monitor") fail(n["role"], where + ": bad role '" + role + "': allowed flight or monitor");
      d.role = role == "monitor" ? Role::kMonitor : Role::kFlight;
    }
    if (n["source"]) d.source = flag(n["source"], where + " source");
    if (n["when"]) {
      const std::string when = text(n["when"], where + " when");
      if (when != "record" && when != "view")
        fail(n["when"], where + ": bad when '" + when +
                            "': allowed record (started only with --record) or view (started only with --view)");
      d.needs_record = when == "record";
      d.needs_view = when == "view";
    }
    if (n["restart"]) {
      const std::string r = text(n["restart"], where + " restart");
      if (r != "on-failure" && r != "never") fail(n["restart"], where + ": bad restart '" + r + "': allowed on-failure or never");
      d.restart = r == "on-failure";
    }
    if (n["fcs_options"]) d.fcs_options = flag(n["fcs_options"], where + " fcs_options");
    if (n["standby"]) d.standby = flag(n["standby"], where + " standby");
    d.publishes = topics(n["publishes"], where + " publishes");
    d.subscribes = topics(n["subscribes"], where + " subscribes");
    if (d.source && d.role == Role::kMonitor) fail(n["source"], where + ": a monitor cannot be the sensor source");
    if (d.standby && (d.source || d.role == Role::kMonitor || !d.fcs_options))
      fail(n["standby"], where + ": standby: true is for a flight node of fcs's that is not the source");
    if (const YAML::Node p = n["params"]) {
      if (!d.fcs_options) fail(p, where + ": params are for an fcs node (its config files); this one has fcs_options: false");
      if (!p.IsMap()) fail(p, where + " params: expected a map FILE: {KEY: VALUE, ...}, e.g. controller: {c1: 0.97}");
      for (const auto& kv : n)  // (the line of the key: a block map's own mark is its first entry)
        if (kv.first.Scalar() == "params") d.params_line = lineOf(kv.first);
      flatten(p, "", where + " params", d.params);
    }
    return d;
  }

  /// params: {controller: {filter1: {wn_radps: 6}}} -> "controller.filter1.wn_radps=6": the
  /// nodes' --param (a sequence as YAML flow text, [1, 2, 3]).
  void flatten(const YAML::Node& n, const std::string& path, const std::string& what, std::vector<std::string>& out) const {
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
      if (key.empty() || key.find_first_of(".=") != std::string::npos)
        fail(kv.first, what + ": bad key '" + key + "': allowed a config file's name, then its keys (no '.' or '=')");
      const std::string at = path.empty() ? key : path + "." + key;
      if (kv.second.IsMap()) {
        if (kv.second.size() == 0) fail(kv.second, what + " " + at + ": an empty map (allowed KEY: VALUE, ...)");
        flatten(kv.second, at, what, out);
      } else if (path.empty()) {
        fail(kv.second, what + " " + at + ": expected a map of the file's keys, e.g. " + at + ": {KEY: VALUE}");
      } else {
        YAML::Emitter e;
        e.SetSeqFormat(YAML::Flow);
        e << kv.second;
        out.push_back(at + "=" + e.c_str());
      }
    }
  }

  NodeSet parse() const {
    YAML::Node root;
    try {
      root = YAML::LoadFile(file_.string());
    } catch (const YAML::BadFile&) {
      throw SetError(file_, 0, "cannot read the node-set file");
    } catch (const YAML::Exception& e) {
      throw SetError(file_, e.mark.line + 1, "not YAML: " + e.msg);
    }
    if (!root.IsMap()) throw SetError(file_, 1, "a node-set file is a map with the keys " + joined(kSetKeys));
    keys(root, kSetKeys, "the node set");
    NodeSet s;
    s.file = file_;
    if (!root["set"]) throw SetError(file_, 1, "no 'set' key: the set's name");
    s.name = text(root["set"], "set");
    if (root["description"]) s.description = text(root["description"], "description");
    if (root["identities_only"]) s.identities_only = flag(root["identities_only"], "identities_only");
    s.external = topics(root["external"], "external");
    if (const YAML::Node vars = root["vars"]) {
      if (!vars.IsMap()) fail(vars, "vars: expected a map of NAME: default value");
      for (const auto& kv : vars) {
        const std::string name = kv.first.as<std::string>();
        if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
          fail(kv.first, "vars: bad name '" + name + "': allowed lower-case letters, digits and '_'");
        s.vars[name] = text(kv.second, "vars " + name);
      }
    }
    const YAML::Node nodes = root["nodes"];
    if (!nodes || !nodes.IsSequence() || nodes.size() == 0)
      throw SetError(file_, nodes ? lineOf(nodes) : 1, "'nodes': expected a list of at least one node");
    std::map<std::string, int> seen;
    for (const YAML::Node& n : nodes) {
      NodeDecl d = node(n);
      if (const auto it = seen.find(d.name); it != seen.end())
        fail(n["name"], "node " + d.name + " is declared twice (first at line " + std::to_string(it->second) + ")");
      seen[d.name] = d.line;
      s.nodes.push_back(std::move(d));
    }
    checkTopics(s, nodes);
    return s;
  }

  /// One source at most; every subscribed topic has a publisher or is external; one
  /// publisher of each single-writer topic.
  void checkTopics(const NodeSet& s, const YAML::Node& nodes) const {
    std::map<std::string, std::vector<std::string>> publishers;
    const NodeDecl* source = nullptr;
    for (std::size_t i = 0; i < s.nodes.size(); ++i) {
      const NodeDecl& d = s.nodes[i];
      if (d.source) {
        if (source) fail(nodes[i], "node " + d.name + ": a second sensor source (the first is " + source->name + ")");
        source = &d;
      }
      for (const std::string& t : d.publishes) {
        std::vector<std::string>& p = publishers[t];
        if (!p.empty() && topicInfo(t)->single_writer)
          fail(nodes[i]["publishes"], "node " + d.name + " publishes " + t + ", which " + p.front() +
                                          " publishes already: one writer owns it (writer_arbiter.hpp; a standby "
                                          "is started by fcs_launch --standby, not declared)");
        p.push_back(d.name);
      }
    }
    for (const std::string& t : s.external)
      if (!publishers[t].empty() && topicInfo(t)->single_writer)
        throw SetError(file_, 0, t + " is declared external but " + publishers[t].front() + " publishes it");
    // (a monitor listens to whatever is there: only a flight node's inputs must be published)
    for (std::size_t i = 0; i < s.nodes.size(); ++i)
      for (const std::string& t : s.nodes[i].role == Role::kFlight ? s.nodes[i].subscribes : std::vector<std::string>{})
        if (publishers[t].empty() && std::find(s.external.begin(), s.external.end(), t) == s.external.end())
          fail(nodes[i]["subscribes"], "node " + s.nodes[i].name + " subscribes " + t +
                                           ", which no node of the set publishes (declare it under external: "
                                           "if your own publisher provides it)");
  }

 private:
  fs::path file_;
};

}  // namespace

NodeSet loadNodeSet(const fs::path& file) { return Parser(file).parse(); }

bool parseVars(const std::vector<std::string>& args, std::map<std::string, std::string>& out) {
  for (const std::string& v : args) {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::fprintf(stderr, "fcs_launch: bad --var '%s': allowed NAME=VALUE\n", v.c_str());
      return false;
    }
    out[v.substr(0, eq)] = v.substr(eq + 1);
  }
  return true;
}

namespace {

/// The scenario a node's args give it (--scenario NAME or --scenario=NAME; a ${NAME} in it
/// expanded from the set's vars: defaults), or the nodes' default, "paper".
std::string scenarioOf(const NodeSet& set, const NodeDecl& d) {
  std::string name = "paper";
  for (std::size_t i = 0; i < d.args.size(); ++i) {
    if (d.args[i] == "--scenario" && i + 1 < d.args.size()) name = d.args[i + 1];
    if (d.args[i].rfind("--scenario=", 0) == 0) name = d.args[i].substr(11);
  }
  const VarExpansion how{
      set, d,
      [&](const std::string& var) -> std::optional<VarValue> {
        if (const auto it = set.vars.find(var); it != set.vars.end()) return VarValue{it->second};
        return std::nullopt;
      },
      [](const std::string&) { return std::string("the check needs a default under vars:"); }};
  return expandVars(name, how, "--scenario '" + name + "'");
}

}  // namespace

void checkParams(const NodeSet& set, const fs::path& config_dir) {
  for (const NodeDecl& d : set.nodes) {
    if (d.params.empty()) continue;
    try {
      config::checkOverrides(config_dir, fs::path(d.exe).filename().string(), d.params, scenarioOf(set, d));
    } catch (const config::ConfigError& e) {
      throw SetError(set.file, d.params_line, "node " + d.name + " params: " + e.what());
    }
  }
}

std::vector<fs::path> resolveExecutables(const NodeSet& set, const fs::path& bin_dir) {
  std::vector<fs::path> out;
  for (const NodeDecl& d : set.nodes) {
    const fs::path exe = fs::path(d.exe).is_absolute() ? fs::path(d.exe) : bin_dir / d.exe;
    std::error_code ec;
    if (!fs::is_regular_file(exe, ec) || access(exe.c_str(), X_OK) != 0)
      throw SetError(set.file, d.line, "node " + d.name + ": executable " + exe.string() +
                                           " not found (or not executable); build the project, or give --build DIR");
    out.push_back(exe);
  }
  return out;
}

fs::path findNodeSet(const std::string& name_or_path, const fs::path& config_dir) {
  const fs::path shipped = config_dir / "nodesets" / (name_or_path + ".yaml");
  const bool bare_name = name_or_path.find('/') == std::string::npos && name_or_path.find(".yaml") == std::string::npos;
  if (bare_name && fs::exists(shipped)) return shipped;
  std::error_code ec;
  if (bare_name && !fs::exists(name_or_path, ec)) {
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(config_dir / "nodesets", ec))
      if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    throw SetError(name_or_path, 0, "no shipped node set of this name in " + (config_dir / "nodesets").string() +
                                        "; shipped: " + joined(names) + " (or give a file's path)");
  }
  return name_or_path;
}

}  // namespace fcs::launch
