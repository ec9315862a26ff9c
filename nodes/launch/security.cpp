#include "security.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "fcs/runtime/topics.hpp"

namespace fcs::launch {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHealth = runtime::kTopicHealth;
constexpr long kValidDays = 3650;  // as the certificates (make_security.sh DAYS)

std::string utc(std::time_t t) {
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", std::gmtime(&t));
  return buf;
}

/// The topics of a set of names, in kTopicTable's order (the parser checked every name).
std::vector<std::string> ordered(const std::set<std::string>& topics) {
  std::vector<std::string> out;
  for (const runtime::TopicInfo& t : runtime::kTopicTable)
    if (topics.count(t.name)) out.emplace_back(t.name);
  return out;
}

void topicsXml(std::string& x, const char* kind, const std::vector<std::string>& topics) {
  if (topics.empty()) return;
  x += std::string("        <") + kind + ">\n          <topics>\n";
  for (const std::string& t : topics) x += "            <topic>" + t + "</topic>\n";
  x += std::string("          </topics>\n        </") + kind + ">\n";
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
  return s.empty() ? "-" : s;
}

}  // namespace

std::vector<Grant> grantsOf(const std::vector<NodeSet>& sets) {
  std::map<std::string, std::pair<std::set<std::string>, std::set<std::string>>> acc;
  for (const NodeSet& s : sets)
    for (const NodeDecl& d : s.nodes) {
      std::vector<std::string> names{d.name};
      if (d.standby) names.push_back(d.name + "_standby");
      for (const std::string& n : names) {
        auto& [pub, sub] = acc[n];
        pub.insert(d.publishes.begin(), d.publishes.end());
        sub.insert(d.subscribes.begin(), d.subscribes.end());
        if (d.fcs_options) pub.insert(kHealth);
        if (d.source) sub.insert(kHealth);
      }
    }
  std::vector<Grant> out;
  for (const auto& [name, ps] : acc) out.push_back({name, ordered(ps.first), ordered(ps.second)});
  return out;
}

std::string subjectOf(const std::string& identity) { return "CN=" + identity + ",O=fcs"; }

std::string permissionsXml(const Grant& g, const std::string& not_before, const std::string& not_after) {
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
      "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
      "omg_shared_ca_permissions.xsd\">\n"
      "  <permissions>\n"
      "    <grant name=\"" + g.identity + "\">\n"
      "      <subject_name>" + subjectOf(g.identity) + "</subject_name>\n"
      "      <validity><not_before>" + not_before + "</not_before><not_after>" + not_after +
      "</not_after></validity>\n"
      "      <allow_rule>\n"
      "        <domains><id_range><min>0</min><max>232</max></id_range></domains>\n";
  topicsXml(x, "publish", g.publishes);
  topicsXml(x, "subscribe", g.subscribes);
  x += "      </allow_rule>\n"
       "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x;
}

int securityCommand(const SecurityOptions& o) {
  const std::regex stamp(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d)");
  const std::time_t now = std::time(nullptr);
  const std::string not_before = o.not_before.empty() ? utc(now - 86400) : o.not_before;
  const std::string not_after = o.not_after.empty() ? utc(now + kValidDays * 86400) : o.not_after;
  for (const std::string& t : {not_before, not_after})
    if (!std::regex_match(t, stamp)) {
      std::fprintf(stderr, "fcs_launch security: bad time '%s': allowed YYYY-MM-DDTHH:MM:SS (UTC)\n", t.c_str());
      return 2;
    }
  if (not_after <= not_before) {
    std::fprintf(stderr, "fcs_launch security: --not-after %s is not after --not-before %s\n", not_after.c_str(),
                 not_before.c_str());
    return 2;
  }
  std::vector<NodeSet> sets;
  for (const std::string& s : o.sets) sets.push_back(loadNodeSet(findNodeSet(s, o.config_dir)));  // SetError: exit 2
  const std::vector<Grant> grants = grantsOf(sets);
  if (!o.overwrite)
    for (const Grant& g : grants)
      if (fs::exists(o.dir / g.identity / "permissions.xml")) {
        std::fprintf(stderr, "fcs_launch security: %s exists: refusing to overwrite it (--overwrite; sign the new "
                             "file again, make_security.sh does)\n", (o.dir / g.identity / "permissions.xml").c_str());
        return 2;
      }
  for (const Grant& g : grants) {
    const fs::path d = o.dir / g.identity;
    std::error_code ec;
    fs::create_directories(d, ec);
    std::ofstream f(d / "permissions.xml", std::ios::trunc);
    f << permissionsXml(g, not_before, not_after);
    f.close();
    if (ec || !f) {
      std::fprintf(stderr, "fcs_launch security: cannot write %s\n", (d / "permissions.xml").c_str());
      return 1;
    }
    std::printf("%s: publishes %s; subscribes %s\n", g.identity.c_str(), joined(g.publishes).c_str(),
                joined(g.subscribes).c_str());
  }
  return 0;
}

}  // namespace fcs::launch
