// compose_check: static checks of docker/compose.yaml, no Docker engine needed.
//   compose_check --repo DIR [--compose FILE] [--secure-compose FILE]
// FILE defaults to DIR/docker/compose.yaml (and DIR/docker/compose.secure.yaml); DIR is
// used for the files the compose file refers to (the DDS profiles, the Dockerfile and its
// ignore file).
// Prints one FAIL line per failed check; exits 0 when all pass, 1 when one
// fails (or the file does not parse), 2 on a bad command line.
// What it checks is the design documented in docker/compose.yaml and
// docker/README.md:
//  - the five node services, fcs_record under the "record" profile and the five
//    node services again under "multihost", nothing else;
//  - one image and one build (context .., docker/Dockerfile, target runtime) for all of them;
//  - each command runs /opt/fcs/bin/<its binary> with --mode ${FCS_MODE:-realtime},
//    --domain ${FCS_DOMAIN:-0} and --duration ${FCS_DURATION:-N};
//  - the local set shares the network and IPC namespaces of fcs_reference_node
//    (network_mode none, ipc shareable, shm_size there; service:fcs_reference_node
//    on the others, which depend on it); nothing publishes ports;
//  - the plant starts last (depends_on the four others) and its --expect names
//    exactly the four others (plus ${FCS_EXPECT_EXTRA:-});
//  - fcs_record writes into a declared volume;
//  - the multihost services use the host network and
//    --profiles-file /opt/fcs/share/fcs/config/dds/profiles_multihost.xml --profile fcs_multihost;
//  - Compose v1 (docker-compose 1.29, Debian 12) accepts it too: the top level holds only
//    services, volumes and x-* extensions (no name:, which v1 refuses; no version:, which
//    v2 calls obsolete);
//  - no restart policy (a restarted lockstep node cannot rejoin; a restarted
//    fcs_reference_node would leave the others in its old namespaces);
//  - the secure override (docker/compose.secure.yaml) holds every service of the compose
//    file and nothing else, each with only volumes and command: the command is the
//    compose file's with --secure /etc/fcs/security once (before --expect), the volumes
//    exactly FCS_SECURITY_DIR's ca_cert.pem, governance.smime and the node's own identity
//    directory, read-only at /etc/fcs/security (never the CA's key or another's identity).
// The file is generated (fcs_launch compose --set sim); ctest docker_compose_generated keeps
// it equal to the generator's output, this checks that output against the design.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kNodes = {"fcs_reference_node", "fcs_noise_node", "fcs_ekf_node",
                                         "fcs_controller_node", "fcs_plant_node"};
const std::string kOwner = "fcs_reference_node";
const std::string kPlant = "fcs_plant_node";
const std::string kRecord = "fcs_record";
const std::string kMultihostSuffix = "_multihost";
// The install tree in the image (docker/Dockerfile): the executables, and the repository's
// config/ where they find it.
const std::string kBinDir = "/opt/fcs/bin/";
const std::string kImageConfig = "/opt/fcs/share/fcs/config/";
const std::string kMultihostFile = kImageConfig + "dds/profiles_multihost.xml";
const std::string kSecurityMount = "/etc/fcs/security";
const std::string kSecurityDirPrefix = "${FCS_SECURITY_DIR:?";
const std::string kExpectExtra = "${FCS_EXPECT_EXTRA:-}";

class Checker {
 public:
  bool expect(bool ok, const std::string& what) {
    ++checks_;
    if (!ok) {
      std::cerr << "FAIL: " << what << "\n";
      ++failures_;
    }
    return ok;
  }
  int checks() const { return checks_; }
  int failures() const { return failures_; }

 private:
  int checks_ = 0;
  int failures_ = 0;
};

std::string scalar(const YAML::Node& n) { return n && n.IsScalar() ? n.Scalar() : std::string(); }

/// A command as its words: a list as it is, a string split on whitespace (as
/// Compose does after interpolation; an empty ${VAR:-} then adds no word).
std::vector<std::string> words(const YAML::Node& n) {
  std::vector<std::string> out;
  if (!n) return out;
  if (n.IsSequence()) {
    for (const auto& item : n) out.push_back(scalar(item));
  } else if (n.IsScalar()) {
    std::istringstream in(n.Scalar());
    out.assign(std::istream_iterator<std::string>(in), std::istream_iterator<std::string>());
  }
  return out;
}

/// Scalars of a list (or a lone scalar).
std::vector<std::string> strings(const YAML::Node& n) {
  std::vector<std::string> out;
  if (!n) return out;
  if (n.IsScalar()) {
    out.push_back(n.Scalar());
  } else if (n.IsSequence()) {
    for (const auto& item : n) out.push_back(scalar(item));
  }
  return out;
}

/// Service names in depends_on, short (list) or long (map) syntax.
std::set<std::string> dependsOn(const YAML::Node& n) {
  std::set<std::string> out;
  if (!n) return out;
  if (n.IsSequence()) {
    for (const auto& item : n) out.insert(scalar(item));
  } else if (n.IsMap()) {
    for (const auto& kv : n) out.insert(kv.first.as<std::string>());
  }
  return out;
}

/// The words after OPT up to the next option; OPT's occurrences counted in COUNT.
std::vector<std::string> valuesOf(const std::vector<std::string>& cmd, const std::string& opt, int& count) {
  std::vector<std::string> out;
  count = 0;
  for (std::size_t i = 0; i < cmd.size(); ++i) {
    if (cmd[i] != opt) continue;
    ++count;
    for (std::size_t j = i + 1; j < cmd.size() && cmd[j].rfind("--", 0) != 0; ++j) out.push_back(cmd[j]);
  }
  return out;
}

/// The single value of OPT, or "" when OPT is missing, repeated or has not exactly one value.
std::string valueOf(const std::vector<std::string>& cmd, const std::string& opt) {
  int count = 0;
  const std::vector<std::string> v = valuesOf(cmd, opt, count);
  return count == 1 && v.size() == 1 ? v[0] : std::string();
}

bool isNumber(const std::string& s) {
  if (s.empty()) return false;
  std::size_t dots = 0;
  for (char c : s) {
    if (c == '.') {
      ++dots;
    } else if (c < '0' || c > '9') {
      return false;
    }
  }
  return dots <= 1 && s != ".";
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " ") + s;
  return out;
}

struct Service {
  std::string name;
  std::string binary;  // the executable it must run
  bool multihost = false;
  bool record = false;
};

void checkService(Checker& c, const YAML::Node& top, const YAML::Node& svc, const Service& s,
                  const std::string& image) {
  const std::string& n = s.name;
  if (!c.expect(svc.IsMap(), n + ": is a map")) return;

  // one build and one image for every service
  const YAML::Node build = svc["build"];
  c.expect(build && build.IsMap() && scalar(build["context"]) == ".." &&
               scalar(build["dockerfile"]) == "docker/Dockerfile" && scalar(build["target"]) == "runtime",
           n + ": build is {context: .., dockerfile: docker/Dockerfile, target: runtime} (the repository root as "
               "context, the runtime image)");
  c.expect(scalar(svc["image"]) == image, n + ": image is '" + image + "' like the other services, got '" +
                                              scalar(svc["image"]) + "'");

  // no restart policy: Compose's default, no
  c.expect(!svc["restart"] || scalar(svc["restart"]) == "no",
           n + ": no restart policy (or \"no\"), got '" + scalar(svc["restart"]) + "'");

  // no exposure, nothing that would undo the namespace design
  for (const char* key : {"ports", "expose", "hostname", "pid", "privileged", "networks"})
    c.expect(!svc[key], n + ": has no '" + key + "'");

  // profiles
  const std::vector<std::string> profiles = strings(svc["profiles"]);
  if (s.multihost) {
    c.expect(profiles == std::vector<std::string>{"multihost"}, n + ": profiles is [multihost]");
  } else if (s.record) {
    c.expect(profiles == std::vector<std::string>{"record"}, n + ": profiles is [record]");
  } else {
    c.expect(profiles.empty(), n + ": has no profiles (the local set always starts)");
  }

  // the command
  const std::vector<std::string> cmd = words(svc["command"]);
  c.expect(!svc["entrypoint"], n + ": sets no entrypoint (the command names the binary)");
  if (!c.expect(!cmd.empty(), n + ": has a command")) return;
  c.expect(cmd[0] == kBinDir + s.binary, n + ": runs " + kBinDir + s.binary + ", got '" + cmd[0] + "'");
  c.expect(valueOf(cmd, "--mode") == "${FCS_MODE:-realtime}",
           n + ": --mode ${FCS_MODE:-realtime} (once), got '" + valueOf(cmd, "--mode") + "'");
  c.expect(valueOf(cmd, "--domain") == "${FCS_DOMAIN:-0}",
           n + ": --domain ${FCS_DOMAIN:-0} (once), got '" + valueOf(cmd, "--domain") + "'");
  const std::string duration = valueOf(cmd, "--duration");
  const std::string dprefix = "${FCS_DURATION:-";
  c.expect(duration.rfind(dprefix, 0) == 0 && duration.size() > dprefix.size() + 1 && duration.back() == '}' &&
               isNumber(duration.substr(dprefix.size(), duration.size() - dprefix.size() - 1)),
           n + ": --duration ${FCS_DURATION:-<seconds>} (once), got '" + duration + "'");
  if (s.binary == "fcs_controller_node")
    c.expect(valueOf(cmd, "--ekf") == "${FCS_EKF:-in}", n + ": --ekf ${FCS_EKF:-in}");

  // namespaces and DDS profile
  const std::string network = scalar(svc["network_mode"]);
  const std::string ipc = scalar(svc["ipc"]);
  const std::set<std::string> deps = dependsOn(svc["depends_on"]);
  for (const auto& d : deps)
    c.expect(d != n && top["services"][d] && !top["services"][d]["profiles"],
             n + ": depends_on " + d + ", a defined service without a profile");
  int pf = 0, pn = 0;
  const std::vector<std::string> pfile = valuesOf(cmd, "--profiles-file", pf);
  const std::vector<std::string> pname = valuesOf(cmd, "--profile", pn);
  if (s.multihost) {
    c.expect(network == "host", n + ": network_mode host (peers on other machines), got '" + network + "'");
    c.expect(!svc["ipc"] && !svc["shm_size"], n + ": no ipc/shm_size (the multihost profile has no shared memory)");
    c.expect(deps.empty(), n + ": no depends_on (the other nodes may run on other hosts)");
    c.expect(pf == 1 && pfile == std::vector<std::string>{kMultihostFile},
             n + ": --profiles-file " + kMultihostFile + " (once)");
    c.expect(pn == 1 && pname == std::vector<std::string>{"fcs_multihost"}, n + ": --profile fcs_multihost (once)");
  } else {
    c.expect(pf == 0 && pn == 0, n + ": no --profiles-file/--profile (the default, local-only fcs_local)");
    if (n == kOwner) {
      c.expect(network == "none",
               n + ": network_mode none (owner of the set's loopback-only namespace), got '" + network + "'");
      c.expect(ipc == "shareable", n + ": ipc shareable (owner of the set's IPC namespace), got '" + ipc + "'");
      c.expect(!scalar(svc["shm_size"]).empty(), n + ": shm_size set (the size of the shared /dev/shm)");
      c.expect(deps.empty(), n + ": no depends_on (it starts first)");
    } else {
      const std::string shared = "service:" + kOwner;
      c.expect(network == shared, n + ": network_mode " + shared + " (one loopback), got '" + network + "'");
      c.expect(ipc == shared, n + ": ipc " + shared + " (one /dev/shm), got '" + ipc + "'");
      c.expect(!svc["shm_size"], n + ": no shm_size (the owner's /dev/shm is used)");
      c.expect(deps.count(kOwner) == 1, n + ": depends_on " + kOwner);
    }
  }

  // the plant: last, and waits for the four others
  if (s.binary == kPlant) {
    int count = 0;
    const std::vector<std::string> expect = valuesOf(cmd, "--expect", count);
    std::multiset<std::string> names;
    for (const auto& e : expect)
      if (e != kExpectExtra) names.insert(e);
    const std::multiset<std::string> others = {"fcs_noise_node", "fcs_ekf_node", "fcs_controller_node",
                                               "fcs_reference_node"};
    c.expect(count == 1 && names == others,
             n + ": --expect names exactly fcs_noise_node fcs_ekf_node fcs_controller_node fcs_reference_node, got '" +
                 join(expect) + "'");
    c.expect(count == 1 && !expect.empty() && cmd.size() >= expect.size() &&
                 std::equal(expect.rbegin(), expect.rend(), cmd.rbegin()),
             n + ": --expect comes last (so that " + kExpectExtra + " adds to it)");
    if (!s.multihost) {
      for (const auto& other : kNodes)
        if (other != kPlant)
          c.expect(deps.count(other) == 1, n + ": depends_on " + other + " (the plant starts last)");
    }
  } else {
    int count = 0;
    valuesOf(cmd, "--expect", count);
    c.expect(count == 0, n + ": no --expect (only the plant gates step 0)");
  }

  // the recorder writes into a declared volume
  if (s.record) {
    const std::string out = valueOf(cmd, "--out");
    bool in_volume = false;
    for (const auto& v : strings(svc["volumes"])) {
      const auto colon = v.find(':');
      if (colon == std::string::npos) continue;
      const std::string source = v.substr(0, colon);
      std::string target = v.substr(colon + 1);
      target = target.substr(0, target.find(':'));
      const YAML::Node declared = top["volumes"];
      if (declared && declared.IsMap() && declared[source] && !target.empty() && out.rfind(target + "/", 0) == 0)
        in_volume = true;
    }
    c.expect(in_volume, n + ": --out '" + out + "' is inside a named volume declared under top-level volumes");
  }
}

/// The secure override SEC against the compose file TOP (see the header).
void checkSecure(Checker& c, const YAML::Node& top, const YAML::Node& sec, const std::vector<Service>& wanted,
                 const std::string& file) {
  if (!c.expect(sec.IsMap() && sec["services"] && sec["services"].IsMap(), file + ": has a 'services' map")) return;
  for (const auto& kv : sec) {
    const std::string key = kv.first.as<std::string>();
    c.expect(key == "services" || key.rfind("x-", 0) == 0, file + ": top-level key '" + key + "' is services or x-*");
  }
  for (const auto& kv : sec["services"]) {
    const std::string name = kv.first.as<std::string>();
    c.expect(top["services"][name].IsDefined(), file + ": service " + name + " is one of docker/compose.yaml's");
  }
  for (const Service& s : wanted) {
    const std::string n = file + ": " + s.name;
    const YAML::Node svc = sec["services"][s.name];
    if (!c.expect(svc.IsDefined() && svc.IsMap(), n + " is overridden (every service runs secure)")) continue;
    if (!top["services"][s.name].IsDefined()) continue;  // (the compose file's check names it)
    for (const auto& kv : svc) {
      const std::string key = kv.first.as<std::string>();
      c.expect(key == "volumes" || key == "command", n + ": sets only volumes and command, got '" + key + "'");
    }
    // the command: the compose file's, with --secure MOUNT once
    std::vector<std::string> cmd = words(svc["command"]);
    const auto at = std::find(cmd.begin(), cmd.end(), "--secure");
    const bool once = std::count(cmd.begin(), cmd.end(), "--secure") == 1 && at + 1 < cmd.end() &&
                      *(at + 1) == kSecurityMount;
    c.expect(once, n + ": --secure " + kSecurityMount + " (once)");
    if (once) cmd.erase(at, at + 2);
    c.expect(cmd == words(top["services"][s.name]["command"]),
             n + ": the command is docker/compose.yaml's with --secure added, got '" + join(cmd) + "'");
    int count = 0;
    const std::vector<std::string> expect = valuesOf(words(svc["command"]), "--expect", count);
    if (count > 0) {
      const std::vector<std::string> full = words(svc["command"]);
      c.expect(std::equal(expect.rbegin(), expect.rend(), full.rbegin()), n + ": --expect comes last");
    }
    // the volumes: exactly the node's part of FCS_SECURITY_DIR, read-only
    std::multiset<std::string> parts;
    bool sources_ok = true;
    for (const std::string& v : strings(svc["volumes"])) {
      const auto close = v.find('}');
      const bool ours = v.rfind(kSecurityDirPrefix, 0) == 0 && close != std::string::npos;
      sources_ok = sources_ok && ours;
      if (!ours) continue;
      const std::string rest = v.substr(close + 1);  // "/PART:MOUNT/PART:ro"
      const std::string part = rest.substr(1, rest.find(':') - 1);
      c.expect(rest == "/" + part + ":" + kSecurityMount + "/" + part + ":ro",
               n + ": volume '" + v + "' mounts FCS_SECURITY_DIR/" + part + " read-only at " + kSecurityMount + "/" +
                   part);
      parts.insert(part);
    }
    c.expect(sources_ok, n + ": every volume comes from " + kSecurityDirPrefix + "...} (FCS_SECURITY_DIR, required)");
    c.expect(parts == std::multiset<std::string>{"ca_cert.pem", "governance.smime", s.binary},
             n + ": mounts exactly ca_cert.pem, governance.smime and " + s.binary +
                 "/ (its own identity; never private/ or another node's)");
  }
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage = "usage: compose_check --repo DIR [--compose FILE] [--secure-compose FILE]\n";
  fs::path repo, compose, secure;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--repo" || a == "--compose" || a == "--secure-compose") && i + 1 < argc) {
      (a == "--repo" ? repo : a == "--compose" ? compose : secure) = argv[++i];
    } else {
      std::cerr << usage;
      return 2;
    }
  }
  if (repo.empty()) {
    std::cerr << usage;
    return 2;
  }
  if (compose.empty()) compose = repo / "docker" / "compose.yaml";
  if (secure.empty()) secure = repo / "docker" / "compose.secure.yaml";

  YAML::Node top, sec;
  for (const fs::path& file : {compose, secure}) {
    try {
      (file == compose ? top : sec) = YAML::LoadFile(file.string());
    } catch (const YAML::Exception& e) {
      std::cerr << "FAIL: " << file.string() << " does not parse as YAML: " << e.what() << "\n";
      return 1;
    }
  }
  Checker c;
  if (!c.expect(top.IsMap() && top["services"] && top["services"].IsMap(),
                compose.string() + ": has a 'services' map")) {
    return 1;
  }

  // the top level as both Compose v1 and v2 take it
  for (const auto& kv : top) {
    const std::string key = kv.first.as<std::string>();
    c.expect(key == "services" || key == "volumes" || key.rfind("x-", 0) == 0,
             compose.string() + ": top-level key '" + key + "' is services, volumes or x-*" +
                 (key == "name" ? " (no top-level 'name': Compose v1, Debian 12's docker-compose, refuses it; "
                                  "give -p fcs)"
                  : key == "version" ? " (no top-level 'version': Compose v2 calls it obsolete)"
                                     : ""));
  }

  std::vector<Service> wanted;
  for (const auto& node : kNodes) wanted.push_back({node, node, false, false});
  wanted.push_back({kRecord, kRecord, false, true});
  for (const auto& node : kNodes) wanted.push_back({node + kMultihostSuffix, node, true, false});

  const YAML::Node services = top["services"];
  std::set<std::string> present;
  for (const auto& kv : services) present.insert(kv.first.as<std::string>());
  for (const auto& s : wanted) c.expect(present.count(s.name) == 1, "service " + s.name + " is defined");
  for (const auto& name : present) {
    const bool known = std::any_of(wanted.begin(), wanted.end(), [&](const Service& s) { return s.name == name; });
    c.expect(known, "service " + name + " is one of the documented services");
  }

  const std::string image = scalar(services[kOwner]["image"]);
  c.expect(!image.empty(), kOwner + ": has an image name (the one every service uses)");
  for (const auto& s : wanted)
    if (present.count(s.name)) checkService(c, top, services[s.name], s, image);
  checkSecure(c, top, sec, wanted, secure.string());

  // the files the compose file relies on
  const std::string multihost_in_repo = "config/" + kMultihostFile.substr(kImageConfig.size());
  const std::string multihost_xml = readFile(repo / multihost_in_repo);
  c.expect(multihost_xml.find("profile_name=\"fcs_multihost\"") != std::string::npos,
           kMultihostFile + " (in the repository: " + multihost_in_repo +
               ") defines the participant profile fcs_multihost");
  const std::string local_xml = readFile(repo / "config/dds/profiles.xml");
  c.expect(local_xml.find("profile_name=\"fcs_local\" is_default_profile=\"true\"") != std::string::npos,
           "config/dds/profiles.xml has fcs_local as the default profile (what the local set uses)");
  c.expect(fs::is_regular_file(repo / "docker/Dockerfile"), "docker/Dockerfile exists");
  c.expect(fs::is_regular_file(repo / "docker/Dockerfile.dockerignore"),
           "docker/Dockerfile.dockerignore exists (BuildKit's ignore file for docker/Dockerfile)");

  if (c.failures() > 0) {
    std::cerr << "compose_check: " << c.failures() << " of " << c.checks() << " checks failed in "
              << compose.string() << "\n";
    return 1;
  }
  std::printf("compose_check: all %d checks passed in %s\n", c.checks(), compose.string().c_str());
  return 0;
}
