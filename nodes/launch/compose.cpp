#include "compose.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <set>
#include <sstream>
#include <vector>

#include "set_vars.hpp"

namespace fcs::launch {
namespace {

namespace fs = std::filesystem;

// What the generator owns: the same for every set (docker/Dockerfile, docker/README.md).
const std::string kImage = "${FCS_IMAGE:-fcs:latest}";
// The install tree in the image (docker/Dockerfile, docker/stage.sh): /opt/fcs/bin and the
// config the executables find next to it, /opt/fcs/share/fcs/config.
const std::string kBinDir = "/opt/fcs/bin";
const std::string kConfigInImage = "/opt/fcs/share/fcs/config";
const std::string kSetDirInImage = kConfigInImage + "/nodesets";  // ${set_dir}: the shipped sets
const std::string kMode = "${FCS_MODE:-realtime}";
const std::string kDomain = "${FCS_DOMAIN:-0}";
// 0 as fcs_launch run without --duration: realtime until stopped, lockstep the scenario's
// duration_s (a lockstep node takes --duration S > 0 as the run's length in sim seconds).
const std::string kDuration = "${FCS_DURATION:-0}";
const std::string kEkf = "${FCS_EKF:-in}";
const std::string kExpectExtra = "${FCS_EXPECT_EXTRA:-}";
const std::string kRecordsVolume = "fcs_records";
const std::string kRecordsMount = "/records";
const std::string kRecord = kRecordsMount + "/${FCS_RECORD_NAME:-latest}";
const std::string kRecordFormat = "${FCS_RECORD_FORMAT:-mcap}";
const std::string kShmSize = "256m";
const std::string kMultihostXml = kConfigInImage + "/dds/profiles_multihost.xml";
const std::string kMultihostProfile = "fcs_multihost";
const std::string kMultihostSuffix = "_multihost";
// The secure override (--secure): the host's make_security.sh directory, required, and where
// each container sees its part of it.
const std::string kSecurityDir =
    "${FCS_SECURITY_DIR:?set it to a launch_scripts/make_security.sh directory}";
const std::string kSecurityMount = "/etc/fcs/security";
constexpr std::size_t kWidth = 110;    // command lines wrap here
constexpr std::size_t kComment = 88;   // comments wrap here

/// A word of a command; may_be_empty: an interpolation that may give no word at all
/// (then the command is a string, which Compose splits after interpolating).
struct Word {
  std::string text;
  bool may_be_empty = false;
};
using Line = std::vector<Word>;

std::string joined(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

/// TEXT as comment lines: FIRST before the first line, CONT before the others.
void comment(std::ostringstream& out, const std::string& text, const std::string& first, const std::string& cont) {
  std::istringstream in(text);
  std::string line = first, word;
  bool empty = true;
  while (in >> word) {
    if (!empty && line.size() + 1 + word.size() > kComment) {
      out << line << "\n";
      line = cont;
      empty = true;
    }
    line += (empty ? "" : " ") + word;
    empty = false;
  }
  out << line << "\n";
}

/// A list item: a YAML double-quoted scalar.
std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (c == '\n') {
      q += "\\n";
      continue;
    }
    q += c;
  }
  return q + "\"";
}

/// A word of a string command, as Compose splits it (shlex): single-quoted when it must be.
std::string shellWord(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string("_./:=,+@%{}$-").find(c) != std::string::npos;
  });
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\"'\"'") : std::string(1, c);
  return q + "'";
}

/// The lines of a command, each wrapped at kWidth: PREFIX before the first, INDENT spaces
/// before the others; SEP after every word but the last, CLOSE after the last.
std::string wrap(const std::vector<std::vector<std::string>>& lines, const std::string& prefix, std::size_t indent,
                 const std::string& sep, const std::string& close) {
  std::string out, line = prefix;
  bool fresh = true;  // nothing on the line yet
  const auto newline = [&] {
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
    line = std::string(indent, ' ');
    fresh = true;
  };
  for (std::size_t l = 0; l < lines.size(); ++l) {
    if (l > 0) newline();
    for (std::size_t w = 0; w < lines[l].size(); ++w) {
      const bool last = l + 1 == lines.size() && w + 1 == lines[l].size();
      const std::string item = lines[l][w] + (last ? close : sep);
      if (!fresh && line.size() + 1 + item.size() > kWidth) newline();
      line += (fresh ? "" : " ") + item;
      fresh = false;
    }
  }
  return out + line + "\n";
}

bool serviceName(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

class Generator {
 public:
  Generator(const NodeSet& set, const ComposeOptions& o) : set_(set), o_(o) {
    for (const NodeDecl& d : set_.nodes) {
      if (!serviceName(d.name))
        throw SetError(set_.file, d.line, "node " + d.name + ": not a compose service name (allowed: letters, digits, _ - .)");
      if (!d.source && !d.needs_record) expect_.push_back(d.name);
      if (!d.source && d.needs_record) recorders_.push_back(d.name);
    }
    for (const NodeDecl& d : set_.nodes)
      if (!d.needs_record && !d.source) {
        owner_ = &d;
        break;
      }
    for (const NodeDecl& d : set_.nodes)
      if (!owner_ && !d.needs_record) owner_ = &d;
    if (!owner_) throw SetError(set_.file, 0, "set " + set_.name + ": no node that always starts (all are when: record)");
    for (const NodeDecl& d : set_.nodes)
      if (!d.needs_record)
        for (const NodeDecl& e : set_.nodes)
          if (e.name == d.name + kMultihostSuffix)
            throw SetError(set_.file, e.line, "node " + e.name + ": the name of " + d.name +
                                                  "'s multihost service (allowed: a name not ending in " +
                                                  kMultihostSuffix + ")");
    // the commands first: they say which variables the header documents
    for (const NodeDecl& d : set_.nodes) {
      local_.push_back(command(d, false));
      if (!d.needs_record) multihost_.push_back(command(d, true));
    }
  }

  std::string text() {
    if (o_.secure) return secureText();
    std::ostringstream out;
    header(out);
    out << "x-fcs-build: &fcs-build\n  context: ..\n  dockerfile: docker/Dockerfile\n  target: runtime\n\n";
    out << "# SCHED_FIFO and mlockall for the realtime executor threads; without them a\n"
           "# node logs that it runs SCHED_OTHER and carries on.\n"
           "x-fcs-caps: &fcs-caps [SYS_NICE, IPC_LOCK]\n\n";
    out << "services:\n  # ------------------------------------------------------------ local set\n";
    for (std::size_t i = 0; i < set_.nodes.size(); ++i) {
      if (i > 0) out << "\n";
      localService(out, set_.nodes[i], local_[i]);
    }
    out << "\n  # ------------------------------------------------------------ profile multihost\n";
    comment(out,
            "UDP only (no shared memory), multicast discovery on every interface of the host: use it only on "
            "networks you control. No depends_on: the nodes may run on other hosts" +
                std::string(source() ? ", and " + source()->name + "'s --expect gate makes the start order irrelevant"
                                     : "") +
                ". On each host: docker compose -p fcs -f docker/compose.yaml --profile multihost up " + owner_->name +
                kMultihostSuffix + " ...",
            "  # ", "  # ");
    std::size_t m = 0;
    for (const NodeDecl& d : set_.nodes) {
      if (d.needs_record) continue;
      if (m > 0) out << "\n";
      multihostService(out, d, multihost_[m++]);
    }
    if (uses_record_) out << "\nvolumes:\n  " << kRecordsVolume << ": {}\n";
    return out.str();
  }

  /// --secure: the override file of the same services, each with --secure and, read-only, the
  /// parts of FCS_SECURITY_DIR that its node loads (docs/security.md): the CA certificate, the
  /// signed governance and its own identity directory; never the CA's key or another's.
  std::string secureText() {
    std::ostringstream out;
    generatedLines(out);
    comment(out,
            "DDS-Security for the set " + set_.name + " of docker/compose.yaml (docs/security.md, docker/README.md): "
            "an override file, given after it. Each service gets --secure " + kSecurityMount +
                " and, read-only at " + kSecurityMount +
                ", the parts of FCS_SECURITY_DIR its node loads: ca_cert.pem, governance.smime and its own "
                "identity directory (NODE/: cert.pem, key.pem, permissions.smime). The CA's key (private/) and "
                "the other nodes' keys stay out of the containers.",
            "# ", "# ");
    out << "#   FCS_SECURITY_DIR=DIR docker compose -p fcs -f docker/compose.yaml -f docker/compose.secure.yaml up\n";
    comment(out,
            "FCS_SECURITY_DIR (required: Compose stops naming it when unset) is the directory made by "
            "launch_scripts/make_security.sh DIR, an absolute path on the host. The other variables are those "
            "of docker/compose.yaml. A command here replaces the service's whole command, so each is the one "
            "of docker/compose.yaml with --secure added.",
            "# ", "# ");
    bool plain = false;
    for (const NodeDecl& d : set_.nodes) plain = plain || !d.fcs_options;
    if (plain)
      comment(out, "Not here: the nodes that are not fcs nodes (fcs_options: false), whose options are their own.",
              "# ", "# ");
    out << "\nservices:\n";
    bool first = true;
    const auto service = [&](const NodeDecl& d, const std::string& name, const std::vector<Line>& cmd) {
      if (!d.fcs_options) return;
      out << (first ? "" : "\n");
      first = false;
      secureService(out, d, name, cmd);
    };
    for (std::size_t i = 0; i < set_.nodes.size(); ++i) service(set_.nodes[i], set_.nodes[i].name, local_[i]);
    std::size_t m = 0;
    for (const NodeDecl& d : set_.nodes)
      if (!d.needs_record) service(d, d.name + kMultihostSuffix, multihost_[m++]);
    return out.str();
  }

 private:
  const NodeDecl* source() const {
    for (const NodeDecl& d : set_.nodes)
      if (d.source) return &d;
    return nullptr;
  }

  std::string setFile() const {
    const fs::path dir = set_.file.parent_path();
    if (dir.filename() == "nodesets" && dir.parent_path().filename() == "config")
      return "config/nodesets/" + set_.file.filename().string();
    return set_.file.filename().string();
  }

  /// The first lines of both files: generated, and the command that regenerates it.
  void generatedLines(std::ostringstream& out) const {
    std::string arg = o_.set_arg.empty() ? set_.name : o_.set_arg;
    for (const auto& [k, v] : o_.vars) arg += " --var " + k + "=" + v;
    if (o_.secure) arg += " --secure";
    out << "# GENERATED by `fcs_launch compose --set " << arg << "` from " << setFile()
        << ": do not edit by hand.\n"
           "# Change the set file (or nodes/launch/compose.cpp) and regenerate:\n"
           "#   build/nodes/fcs_launch compose --set "
        << arg << " --out docker/" << (o_.secure ? "compose.secure.yaml" : "compose.yaml")
        << "\n"
           "# ctest docker_compose_generated fails while this file and the generated one differ.\n"
           "#\n";
  }

  void header(std::ostringstream& out) const {
    const std::string dc = "docker compose -p fcs -f docker/compose.yaml";
    generatedLines(out);
    comment(out, "The fcs DDS node set " + set_.name + (set_.description.empty() ? "" : " (" + set_.description + ")") +
                     ", one container per node (see docker/README.md):",
            "# ", "# ");
    out << "#   " << dc << " build\n"
        << "#   " << dc << " up                      # realtime, until stopped (FCS_DURATION=S: S s)\n"
        << "#   FCS_MODE=lockstep " << dc << " up    # lockstep: the scenario, ends by itself\n";
    comment(out,
            "Compose v1 (docker-compose 1.29, Debian 12) takes the same file: docker-compose -p fcs -f "
            "docker/compose.yaml up. There is no top-level name: v1 refuses it (\"'name' does not match any of "
            "the regexes: '^x-'\"), only v2 knows it. The project name is -p fcs (or COMPOSE_PROJECT_NAME=fcs); "
            "without either it is the directory's, docker.",
            "# ", "# ");
    out << "# Environment (all optional):\n"
        << "#   FCS_MODE          realtime (default) or lockstep\n"
        << "#   FCS_DURATION      run length in s (default 0: realtime until stopped, lockstep the scenario's)\n"
        << "#   FCS_DOMAIN        DDS domain id 0..232 (default 0)\n";
    if (!ekf_nodes_.empty())
      comment(out, "in (default) or out: the ${ekf} of " + joined(ekf_nodes_, ", "),
              "#   FCS_EKF           ", "#                     ");
    if (uses_expect_ && source())
      comment(out, "more nodes " + source()->name + " waits for before step 0" +
                       (recorders_.empty() ? std::string()
                                           : " (" + joined(recorders_, ", ") + " with the \"record\" profile)"),
              "#   FCS_EXPECT_EXTRA  ", "#                     ");
    if (uses_record_)
      out << "#   FCS_RECORD_NAME   recording directory in the " << kRecordsVolume
          << " volume (default latest)\n";
    if (uses_record_format_) out << "#   FCS_RECORD_FORMAT mcap (default: run.mcap) or csv (one file a topic)\n";
    out << "#   FCS_IMAGE         image name (default fcs:latest)\n#\n";
    const std::string& own = owner_->name;
    comment(out,
            "Local set (no profile): every container shares the network namespace and the IPC namespace of " + own +
                ", the first node of the set that always starts (and is not the source).",
            "# ", "# ");
    comment(out,
            "- network: the default DDS profile (fcs_local, config/dds/profiles.xml) talks on 127.0.0.1 only, so "
            "the nodes must share one loopback. The owner has network_mode none: the shared namespace holds "
            "loopback only, nothing is reachable from or to the outside. One namespace also gives every node the "
            "same addresses and hostname, which is how Fast DDS decides that a peer is on the same host and may "
            "use shared memory.",
            "#  ", "#    ");
    comment(out,
            "- shared memory: Fast DDS SHM segments are files in /dev/shm, which Docker mounts per IPC namespace; "
            "ipc shareable on the owner and service:" +
                own +
                " on the others give them one /dev/shm, sized by the owner's shm_size. This is required: peers in "
                "one network namespace count as local, so Fast DDS sends their data over SHM, which needs the same "
                "/dev/shm.",
            "#  ", "#    ");
    if (!recorders_.empty())
      comment(out, "Profile \"record\": the nodes declared when: record (" + joined(recorders_, ", ") +
                       "), in the local set only.",
              "# ", "# ");
    comment(out,
            "Profile \"multihost\": the same " + std::to_string(multihost_.size()) +
                " nodes on the host's network with the UDP-only profile config/dds/profiles_multihost.xml "
                "(fcs_multihost), to spread the set over machines; name the services to run on each host.",
            "# ", "# ");
    comment(out,
            "No restart policy (Compose's default, no): the set's restart: applies under fcs_launch run --respawn, "
            "in realtime only. A compose file cannot tie a policy to FCS_MODE, a lockstep node restarted mid-run "
            "cannot rejoin, and a restarted " +
                own + " would leave the others in its old namespaces.",
            "# ", "# ");
    out << "\n";
  }

  void localService(std::ostringstream& out, const NodeDecl& d, const std::vector<Line>& cmd) const {
    const bool own = &d == owner_;
    if (own) {
      out << "  # Started first: it owns the network and IPC namespaces of the set.\n";
    } else if (d.needs_record) {
      comment(out,
              "Profile \"record\" (when: record): started only with --profile record." +
                  std::string(usesRecord(d) ? " ${record} is " + kRecord + ", in the " + kRecordsVolume + " volume." : "") +
                  (d.role == Role::kMonitor ? " In realtime it ends after FCS_DURATION like the nodes; in lockstep it "
                                              "runs until stopped (docker compose stop " + d.name + ")."
                                            : "") +
                  (uses_expect_ && source() ? " Set FCS_EXPECT_EXTRA=" + d.name + " so that " + source()->name +
                                                  " waits for it and it gets the run from step 0."
                                            : ""),
              "  # ", "  # ");
    } else if (d.source) {
      comment(out,
              "The sensor source (source: true): started last, after every node that always starts; it sends step "
              "0 once every node named by --expect reports READY." +
                  std::string(stringForm(cmd) ? " (A string command, not a list, so that an empty FCS_EXPECT_EXTRA "
                                                "adds no argument at all.)"
                                              : ""),
              "  # ", "  # ");
    }
    out << "  " << d.name << ":\n";
    if (d.needs_record) out << "    profiles: [record]\n";
    out << "    build: *fcs-build\n    image: " << kImage << "\n";
    if (own) {
      out << "    network_mode: none\n    ipc: shareable\n    shm_size: " << kShmSize << "\n";
    } else {
      out << "    network_mode: \"service:" << owner_->name << "\"\n    ipc: \"service:" << owner_->name << "\"\n";
    }
    out << "    cap_add: *fcs-caps\n";
    if (!own) {
      std::vector<std::string> deps{owner_->name};
      if (d.source)
        for (const NodeDecl& e : set_.nodes)
          if (&e != owner_ && !e.source && !e.needs_record) deps.push_back(e.name);
      out << "    depends_on: [" << joined(deps, ", ") << "]\n";
    }
    if (usesRecord(d)) out << "    volumes:\n      - " << kRecordsVolume << ":" << kRecordsMount << "\n";
    out << render(cmd);
  }

  void secureService(std::ostringstream& out, const NodeDecl& d, const std::string& service,
                     const std::vector<Line>& cmd) const {
    out << "  " << service << ":\n    volumes:\n";
    for (const std::string& part : {std::string("ca_cert.pem"), std::string("governance.smime"), d.name})
      out << "      - " << quoted(kSecurityDir + "/" + part + ":" + kSecurityMount + "/" + part + ":ro") << "\n";
    out << render(cmd);
  }

  void multihostService(std::ostringstream& out, const NodeDecl& d, const std::vector<Line>& cmd) const {
    out << "  " << d.name << kMultihostSuffix << ":\n    profiles: [multihost]\n    build: *fcs-build\n    image: "
        << kImage << "\n    network_mode: host\n    cap_add: *fcs-caps\n";
    out << render(cmd);
  }

  static bool stringForm(const std::vector<Line>& cmd) {
    for (const Line& l : cmd)
      for (const Word& w : l)
        if (w.may_be_empty) return true;
    return false;
  }

  static std::string render(const std::vector<Line>& cmd) {
    std::vector<std::vector<std::string>> lines;
    const bool str = stringForm(cmd);
    for (const Line& l : cmd) {
      if (l.empty()) continue;
      lines.emplace_back();
      for (const Word& w : l) lines.back().push_back(str ? (w.may_be_empty ? w.text : shellWord(w.text)) : quoted(w.text));
    }
    if (str) return "    command: >-\n" + wrap(lines, "      ", 6, "", "");
    return wrap(lines, "    command: [", 14, ",", "]");
  }

  bool usesRecord(const NodeDecl& d) const { return record_nodes_.count(d.name) > 0; }

  /// The command of node D: its executable in the image, the options of every fcs node (and
  /// the multihost DDS profile), then its arguments with ${...} as Compose interpolations.
  std::vector<Line> command(const NodeDecl& d, bool multihost) {
    const std::string exe =
        fs::path(d.exe).is_absolute() ? d.exe : (fs::path(kBinDir) / d.exe).lexically_normal().string();
    std::vector<Line> cmd;
    cmd.push_back(Line{Word{exe}});
    if (d.fcs_options) {
      cmd[0].insert(cmd[0].end(), {{"--mode"}, {kMode}});
      cmd.push_back({{"--domain"}, {kDomain}, {"--duration"}, {kDuration}});
      if (multihost) cmd.push_back({{"--profiles-file"}, {kMultihostXml}, {"--profile"}, {kMultihostProfile}});
      if (o_.secure) cmd.push_back({{"--secure"}, {kSecurityMount}});
      for (const std::string& param : d.params) {
        std::string escaped;  // (a $ in a value is Compose's: escaped)
        for (const char c : param) escaped += c == '$' ? std::string("$$") : std::string(1, c);
        cmd.push_back({{"--param"}, {escaped}});
      }
    }
    Line args;
    for (const std::string& a : d.args) {
      if (a == "${expect}") {
        for (const std::string& e : expect_) args.push_back({e});
        args.push_back({kExpectExtra, true});
        uses_expect_ = true;
        continue;
      }
      args.push_back({expand(a, d)});
    }
    cmd.push_back(args);
    return cmd;
  }

  /// TEXT with ${NAME} filled in as fcs_launch run does, in Compose's syntax: the launcher's
  /// own variables become FCS_* interpolations, the set's vars: their defaults, and every
  /// other $ is escaped ($$).
  std::string expand(const std::string& text, const NodeDecl& d) {
    const std::string what = "argument '" + text + "'";
    const auto refuse = [&](const std::string& why) { throw SetError(set_.file, d.line, "node " + d.name + ": " + what + why); };
    const VarExpansion how{
        set_, d,
        [&](const std::string& name) -> std::optional<VarValue> {
          if (name == "ekf") {
            if (std::find(ekf_nodes_.begin(), ekf_nodes_.end(), d.name) == ekf_nodes_.end()) ekf_nodes_.push_back(d.name);
            return VarValue{kEkf, false};
          }
          if (name == "mode") return VarValue{kMode, false};
          if (name == "domain") return VarValue{kDomain, false};
          if (name == "record") {
            record_nodes_.insert(d.name);
            uses_record_ = true;
            return VarValue{kRecord, false};
          }
          if (name == "record_format") {
            uses_record_format_ = true;
            return VarValue{kRecordFormat, false};
          }
          if (name == "set_dir") return VarValue{kSetDirInImage, false};
          // (FCS_EXPECT_EXTRA does not reach it: Compose v1 has no ${VAR:+...})
          if (name == "expect_csv") return VarValue{joined(expect_, ","), false};
          if (name == "expect") refuse(": ${expect} is a whole argument (allowed: \"${expect}\" alone)");
          if (name == "vehicle")
            refuse(" names ${vehicle}: a compose project flies one vehicle, in its domain FCS_DOMAIN (allowed in "
                   "compose: ${ekf} ${mode} ${domain} ${record} ${record_format} ${expect} ${expect_csv} "
                   "${set_dir} and the set's vars)");
          if (const auto var = o_.vars.find(name); var != o_.vars.end()) return VarValue{var->second};
          if (const auto it = set_.vars.find(name); it != set_.vars.end()) return VarValue{it->second};
          return std::nullopt;
        },
        [](const std::string& name) {
          return "give fcs_launch compose --var " + name + "=VALUE (a path in the image), or a default under vars:";
        },
        true};
    return expandVars(text, how, what);
  }

  const NodeSet& set_;
  const ComposeOptions& o_;
  const NodeDecl* owner_ = nullptr;
  std::vector<std::string> expect_, recorders_, ekf_nodes_;  // ekf_nodes_: those naming ${ekf}
  std::set<std::string> record_nodes_;                         // those naming ${record}
  std::vector<std::vector<Line>> local_, multihost_;
  bool uses_expect_ = false, uses_record_ = false, uses_record_format_ = false;
};

}  // namespace

std::string composeFile(const NodeSet& set, const ComposeOptions& options) {
  // The live view (when: view) is not a service: the set's network namespace has loopback only
  // (network_mode: none), so nothing outside could reach its port.
  NodeSet services = set;
  services.nodes.erase(std::remove_if(services.nodes.begin(), services.nodes.end(),
                                      [](const NodeDecl& d) { return d.needs_view; }),
                       services.nodes.end());
  return Generator(services, options).text();
}

int writeComposeFile(const NodeSet& set, const std::string& set_arg, const std::vector<std::string>& vars,
                     bool secure, const fs::path& out) {
  ComposeOptions o;
  o.set_arg = set_arg;
  o.secure = secure;
  if (!parseVars(vars, o.vars)) return 2;
  const std::string text = composeFile(set, o);
  if (out.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
  std::ofstream f(out, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) {
    std::fprintf(stderr, "fcs_launch: error: cannot write %s\n", out.c_str());
    return 1;
  }
  return 0;
}

}  // namespace fcs::launch
