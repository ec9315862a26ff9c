#include "run.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <poll.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "children.hpp"
#include "fcs/config/default_dir.hpp"
#include "fcs/runtime/clock.hpp"
#include "health_watch.hpp"
#include "set_vars.hpp"

namespace fcs::launch {
namespace {

namespace fs = std::filesystem;
using runtime::monotonicNs;

// Signals reach the loop through a self-pipe: the handler only stores and writes (async-signal-safe).
std::atomic<int> g_signal{0};
std::atomic<int> g_signals{0};  // how many came: a second one while stopping hurries the stop
int g_pipe[2] = {-1, -1};
void onSignal(int sig) {
  if (g_signal.load() == 0) g_signal.store(sig);
  g_signals.fetch_add(1);
  const char c = 1;
  (void)!write(g_pipe[1], &c, 1);
}

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kFinishNs = 15'000 * kMs;      // after the first node ended: the others' time to end
constexpr std::int64_t kRespawnFirstNs = 500 * kMs;   // back-off 0.5 s, doubling ...
constexpr std::int64_t kRespawnCapNs = 8'000 * kMs;   // ... to at most 8 s;
constexpr std::int64_t kRespawnResetNs = 10'000 * kMs;  // started over once a node stayed up 10 s
constexpr std::int64_t kRespawnLateNs = 1'000 * kMs;  // no restart less than back-off + 1 s before the end
constexpr std::int64_t kReadyGraceNs = 2'000 * kMs;  // a node not yet reporting may lack its SIGTERM handler

struct Proc {
  const NodeDecl* decl = nullptr;
  std::vector<std::string> argv;
  std::size_t duration_arg = 0;  ///< index of --duration's value in argv (0: none), shortened for a restart
  pid_t pid = 0;
  std::string start_ticks;       ///< of pid (/proc/PID/stat field 22), taken when it started
  bool live = false;
  bool self_ends = false;        ///< ends on its own when the run ends (else the launcher stops it)
  bool ended = false;            ///< exited 0 at the end of the run, or stopped
  int status = 0;                ///< its last wait status
  std::int64_t started_ns = 0;
  std::int64_t restart_at_ns = 0;  ///< a restart is due then (0: none)
  std::int64_t backoff_ns = kRespawnFirstNs;
  int streak = 0, restarts = 0;
  std::string hung;              ///< why the launcher killed it (no health), for its restart line
};

class Launcher {
 public:
  Launcher(const NodeSet& set, const RunOptions& o) : set_(set), o_(o) {}

  int run() {
    prepare();  // (a bad argument of the set is an error before anything is written or started)
    fs::create_directories(o_.run_dir);
    log_.open(o_.run_dir / "launcher.log", std::ios::app);
    std::ofstream(o_.run_dir / "launcher.pid") << getpid() << " " << startTicks(getpid()) << "\n";
    std::ofstream commands(o_.run_dir / "commands.txt");
    for (const Proc& p : procs_) {
      for (const std::string& a : p.argv) commands << a << " ";
      commands << "\n";
    }
    installSignals();
    runtime::DdsOptions d;
    d.profiles_file = (o_.config_dir.empty() ? config::defaultConfigDir() : o_.config_dir) / "dds" / "profiles.xml";
    // UDP only (no shared memory): a launcher killed with SIGKILL leaves no segment behind
    d.participant_profile = "fcs_local_udp";
    d.domain = o_.domain;
    d.name = "fcs_launch";
    d.vehicle = o_.vehicle;
    d.secure_dir = o_.secure_dir;
    runtime::loadProfiles(d.profiles_file);
    health_ = std::make_unique<HealthWatch>(d);
    say("run directory: " + o_.run_dir.string());
    say("set " + set_.name + " (" + set_.file.string() + "): " + std::to_string(procs_.size()) + " nodes, mode " +
        o_.mode + ", domain " + std::to_string(o_.domain) + (o_.vehicle.empty() ? "" : ", vehicle " + o_.vehicle) +
        (o_.secure_dir.empty() ? "" : ", DDS-Security " + o_.secure_dir.string()) +
        (o_.duration_s && *o_.duration_s > 0.0 ? ", " + number(*o_.duration_s) + " s" : ""));
    t0_ = monotonicNs();
    for (Proc& p : procs_)
      if (!p.decl->source) start(p);
    for (Proc& p : procs_)
      if (p.decl->source) start(p);
    const std::string until = o_.mode == "lockstep" ? "the last lockstep step" + (o_.duration_s && *o_.duration_s > 0.0
                                                                                   ? " (" + number(*o_.duration_s) + " s)"
                                                                                   : std::string())
                              : ends()              ? number(*o_.duration_s) + " s"
                                                    : "SIGINT/SIGTERM";
    std::printf("running until %s; Ctrl-C or launch_scripts/stop_nodeset.sh %s stops it\n", until.c_str(),
                o_.run_dir.c_str());
    std::fflush(stdout);
    return watch();
  }

 private:
  bool ends() const { return o_.mode == "lockstep" || (o_.duration_s && *o_.duration_s > 0.0); }

  static std::string number(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }

  void say(const std::string& line) {
    std::fprintf(stderr, "fcs_launch: %s\n", line.c_str());
    log_ << line << "\n" << std::flush;
  }

  static void installSignals() {
    if (pipe(g_pipe) != 0) throw std::runtime_error("cannot make the signal pipe");
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &sa, nullptr);
    signal(SIGPIPE, SIG_IGN);  // a closed stdout makes a message fail, not the launcher die with its nodes up
  }

  /// The set's nodes and the standbys asked for: each standby a copy of its primary's
  /// declaration, named NAME_standby, started right after it.
  std::vector<const NodeDecl*> declarations() {
    for (const std::string& name : o_.standby) {
      const auto it = std::find_if(set_.nodes.begin(), set_.nodes.end(), [&](const NodeDecl& d) { return d.name == name; });
      if (it == set_.nodes.end() || !it->standby) {
        std::string allowed;
        for (const NodeDecl& d : set_.nodes)
          if (d.standby) allowed += (allowed.empty() ? "" : ", ") + d.name;
        throw SetError(set_.file, it == set_.nodes.end() ? 0 : it->line,
                       "--standby " + name + ": allowed a node the set declares standby: true (" +
                           (allowed.empty() ? std::string("none") : allowed) + ")");
      }
      NodeDecl s = *it;
      s.name = name + "_standby";
      s.args.push_back("--standby");
      standbys_.push_back(std::move(s));
    }
    std::vector<const NodeDecl*> out;
    for (const NodeDecl& d : set_.nodes) {
      out.push_back(&d);
      for (const NodeDecl& s : standbys_)
        if (s.name == d.name + "_standby") out.push_back(&s);
    }
    return out;
  }

  /// The command line of each node: its executable, the options every fcs node takes, and the
  /// set's arguments with ${...} filled in.
  void prepare() {
    const std::vector<fs::path> set_exes = resolveExecutables(set_, o_.bin_dir);
    std::map<std::string, fs::path> exe_of;
    for (std::size_t i = 0; i < set_.nodes.size(); ++i) exe_of[set_.nodes[i].exe] = set_exes[i];
    const std::vector<const NodeDecl*> decls = declarations();
    std::vector<std::string> expect;
    for (const NodeDecl* d : decls)
      // (the source never waits for a viewer: a live view that joins late misses the first samples, no more)
      if (!d->source && !d->needs_view && (!d->needs_record || !o_.record_dir.empty())) expect.push_back(d->name);
    std::string expect_csv;
    for (const std::string& e : expect) expect_csv += (expect_csv.empty() ? "" : ",") + e;
    for (const NodeDecl* decl : decls) {
      const NodeDecl& d = *decl;
      if (d.needs_record && o_.record_dir.empty()) continue;
      if (d.needs_view && !o_.view) continue;
      Proc p;
      p.decl = &d;
      p.argv = {exe_of.at(d.exe).string()};
      if (d.fcs_options) {
        for (const char* a : {"--mode", o_.mode.c_str(), "--domain"}) p.argv.emplace_back(a);
        p.argv.push_back(std::to_string(o_.domain));
        if (!o_.config_dir.empty()) p.argv.insert(p.argv.end(), {"--config", o_.config_dir.string()});
        if (o_.duration_s && *o_.duration_s > 0.0) {  // (lockstep: the run's length in sim seconds, every node's)
          p.argv.insert(p.argv.end(), {"--duration", number(*o_.duration_s)});
          p.duration_arg = p.argv.size() - 1;
        }
        if (!o_.vehicle.empty()) p.argv.insert(p.argv.end(), {"--vehicle", o_.vehicle});
        if (!o_.secure_dir.empty()) p.argv.insert(p.argv.end(), {"--secure", o_.secure_dir.string()});
        // a restarted node rejoins over UDP at once; over shared memory it waits for the dead port's check
        if (o_.respawn) p.argv.insert(p.argv.end(), {"--profile", "fcs_local_udp"});
      }
      for (const std::string& param : d.params) p.argv.insert(p.argv.end(), {"--param", param});
      for (const std::string& a : d.args) {
        if (a == "${expect}") {
          p.argv.insert(p.argv.end(), expect.begin(), expect.end());
          continue;
        }
        p.argv.push_back(substitute(a, expect_csv, d));
      }
      p.self_ends = ends() && (d.role == Role::kFlight || o_.mode == "realtime");
      procs_.push_back(std::move(p));
    }
  }

  /// ${NAME} filled in: the launcher's own (ekf mode record record_format domain vehicle
  /// expect_csv set_dir), then --var NAME=VALUE, then the set's vars: defaults.
  std::string substitute(const std::string& a, const std::string& expect_csv, const NodeDecl& d) const {
    const std::map<std::string, std::string> own = {
        {"ekf", o_.ekf},
        {"mode", o_.mode},
        {"record", o_.record_dir.string()},
        {"record_format", o_.record_format},
        {"domain", std::to_string(o_.domain)},
        {"vehicle", o_.vehicle},
        {"expect_csv", expect_csv},
        {"set_dir", fs::absolute(set_.file).parent_path().string()}};
    const VarExpansion how{
        set_, d,
        [&](const std::string& name) -> std::optional<VarValue> {
          if (const auto it = own.find(name); it != own.end()) return VarValue{it->second, false};
          if (const auto it = o_.vars.find(name); it != o_.vars.end()) return VarValue{it->second};
          if (const auto it = set_.vars.find(name); it != set_.vars.end()) return VarValue{it->second};
          return std::nullopt;
        },
        [](const std::string& name) { return "give fcs_launch --var " + name + "=VALUE, or a default under vars:"; }};
    return expandVars(a, how, "argument '" + a + "'");
  }

  /// Starts p; a restart (p.restarts > 0) keeps the old log as NAME.log.N and runs for what is
  /// left of --duration.
  void start(Proc& p) {
    const fs::path log = o_.run_dir / (p.decl->name + ".log");
    const fs::path old_log = o_.run_dir / (p.decl->name + ".log." + std::to_string(p.restarts));
    if (p.restarts > 0 && fs::exists(log)) fs::rename(log, old_log);
    if (p.restarts > 0 && p.duration_arg != 0)
      p.argv[p.duration_arg] = number(static_cast<double>(runEndNs() - monotonicNs()) * 1e-9);
    health_->forget(p.decl->name);
    const pid_t old = p.pid;
    p.pid = spawn(p.argv, log, p.restarts);
    p.start_ticks = startTicks(p.pid);
    p.live = true;
    p.started_ns = monotonicNs();
    p.restart_at_ns = 0;
    std::ofstream(o_.run_dir / (p.decl->name + ".pid")) << p.pid << "\n";
    writePids();
    std::printf("started %-28s pid %d\n", p.decl->name.c_str(), p.pid);
    if (p.restarts > 0) {
      const std::string line = "respawned " + p.decl->name + ": pid " + std::to_string(p.pid) + " replaces pid " +
                               std::to_string(old);
      std::printf("%s (restart %d of %d; old log %s)\n", line.c_str(), p.streak, o_.respawn_max_attempts,
                  old_log.c_str());
      respawnLog(line);
    }
    std::fflush(stdout);
  }

  /// With --duration: when the run ends (monotonic ns).
  std::int64_t runEndNs() const { return t0_ + static_cast<std::int64_t>(*o_.duration_s * 1e9); }

  /// A line of RUN/respawn.log, after the UTC time of day.
  void respawnLog(const std::string& line) const {
    timespec now{};
    clock_gettime(CLOCK_REALTIME, &now);
    tm utc{};
    gmtime_r(&now.tv_sec, &utc);
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "%02d:%02d:%02d.%03ld", utc.tm_hour, utc.tm_min, utc.tm_sec, now.tv_nsec / 1'000'000);
    std::ofstream(o_.run_dir / "respawn.log", std::ios::app) << stamp << " " << line << "\n";
  }

  /// RUN/nodes.pids, the newest process of every node started a line: PID NAME START_TICKS EXE
  /// (stop_nodeset.sh signals a PID only while it still started then and still runs EXE: never
  /// a reused PID, and never a node that already ended).
  void writePids() const {
    std::ofstream out(o_.run_dir / "nodes.pids");
    for (const Proc& p : procs_)
      if (p.pid != 0)
        out << p.pid << " " << p.decl->name << " " << p.start_ticks << " " << fs::path(p.argv[0]).filename().string()
            << "\n";
  }

  /// The supervision loop, until the run ends, a node fails or a signal comes.
  int watch() {
    std::int64_t finish_deadline = 0, status_due = t0_ + 2'000 * kMs;
    const std::int64_t run_deadline =
        o_.mode == "realtime" && ends() ? t0_ + static_cast<std::int64_t>((*o_.duration_s + 60.0) * 1e9) : 0;
    const bool tty = isatty(STDERR_FILENO);
    for (;;) {
      pollfd pfd{g_pipe[0], POLLIN, 0};
      poll(&pfd, 1, 50);
      if (const int sig = g_signal.load(); sig != 0) return stopOnSignal(sig);
      const std::int64_t now = monotonicNs();
      if (const int rc = reap(now); rc >= 0) return rc;
      if (o_.respawn) {
        checkHung(now);
        for (Proc& p : procs_)
          if (p.restart_at_ns != 0 && now >= p.restart_at_ns) {
            ++p.restarts;
            start(p);
          }
      }
      noteReady(now);
      bool pending_self = false, first_ended = false;
      for (const Proc& p : procs_) {
        pending_self = pending_self || (p.self_ends && (p.live || p.restart_at_ns != 0));
        first_ended = first_ended || p.ended;
      }
      if ((ends() && !pending_self) || source_done_) return finishRun();
      if (first_ended && finish_deadline == 0) finish_deadline = now + kFinishNs;
      if (finish_deadline != 0 && now > finish_deadline)
        return fail("the run ended but " + pendingNames() + " did not end within 15 s", nullptr);
      if (run_deadline != 0 && now > run_deadline) return fail("still running 60 s past --duration: " + pendingNames(), nullptr);
      if (tty && now >= status_due) {
        printStatus();
        status_due = now + 2'000 * kMs;
      }
    }
  }

  /// Reaps every child that ended; returns an exit code when the set must stop, else -1.
  int reap(std::int64_t now) {
    int st = 0;
    for (pid_t pid; (pid = waitpid(-1, &st, WNOHANG)) > 0;) {
      Proc* p = find(pid);
      if (!p) continue;
      p->live = false;
      p->status = st;
      writePids();
      const std::string how = describeStatus(st);
      const bool clean = WIFEXITED(st) && WEXITSTATUS(st) == 0;
      if (clean && p->decl->source && !p->self_ends) {
        // a source whose input ended (a file, a replay) ends an open-ended run
        p->ended = true;
        source_done_ = true;
        say(p->decl->name + " (the source) ended: the run is over");
        continue;
      }
      if (clean && p->self_ends) {
        p->ended = true;
        std::printf("ended   %-28s exit 0\n", p->decl->name.c_str());
        std::fflush(stdout);
        continue;
      }
      const std::string what = p->decl->name + " " + (p->hung.empty() ? how : p->hung + ", " + how);
      if (o_.respawn && !clean && p->decl->restart) {
        const std::string who = p->decl->name + " (pid " + std::to_string(p->pid) + ") " +
                                (p->hung.empty() ? how : p->hung + ", " + how);
        if (scheduleRestart(*p, now, who)) continue;
        if (p->streak >= o_.respawn_max_attempts)
          return fail(who + " again: gave up after " + std::to_string(o_.respawn_max_attempts) +
                          " restart(s) in a row (--respawn-max-attempts), see " + logOf(*p), p);
      }
      if (p->decl->role == Role::kMonitor) {
        say("monitor " + what + ": the flight goes on (a monitor never stops it), see " + logOf(*p));
        p->ended = true;
        continue;
      }
      if (clean) return fail(p->decl->name + " stopped on its own (exit 0) before the run ended", p);
      return fail(what + ", see " + logOf(*p), p);
    }
    return -1;
  }

  /// Schedules p's restart after its back-off and says so; false when it is not to be restarted
  /// (its attempts are used up, or the run ends too soon): then it fails as without --respawn.
  bool scheduleRestart(Proc& p, std::int64_t now, const std::string& who) {
    if (now - p.started_ns > kRespawnResetNs) {  // it stayed up long enough: back-off and attempts start over
      p.streak = 0;
      p.backoff_ns = kRespawnFirstNs;
    }
    if (p.streak >= o_.respawn_max_attempts) return false;
    if (o_.duration_s && *o_.duration_s > 0.0 && now + p.backoff_ns + kRespawnLateNs > runEndNs()) {
      say("respawn: " + who + " less than " + number(static_cast<double>(p.backoff_ns + kRespawnLateNs) * 1e-9) +
          " s before the end of the run: not restarted");
      return false;
    }
    ++p.streak;
    p.restart_at_ns = now + p.backoff_ns;
    const std::string line = "respawn: " + who + "; restart " + std::to_string(p.streak) + " of " +
                             std::to_string(o_.respawn_max_attempts) + " in " +
                             number(static_cast<double>(p.backoff_ns) * 1e-9) + " s";
    say(line);
    respawnLog(line);
    p.backoff_ns = std::min(2 * p.backoff_ns, kRespawnCapNs);
    p.hung.clear();
    return true;
  }

  /// --respawn: a live node that reported once and then fell silent on fcs/health is hung
  /// (SIGSTOP, a spin in a library): it is killed, and restarted like a dead one.
  void checkHung(std::int64_t now) {
    for (Proc& p : procs_) {
      if (!p.live || !p.hung.empty() || !p.decl->fcs_options) continue;
      const NodeReport r = health_->report(p.decl->name);
      const std::int64_t since = r.received_ns != 0 ? r.received_ns : p.started_ns;
      const double silent_s = static_cast<double>(now - since) * 1e-9;
      if (r.received_ns != 0 && silent_s > o_.health_timeout_s) {
        p.hung = "hung (no fcs/health for " + number(silent_s) + " s)";
        kill(p.pid, SIGKILL);
      }
    }
  }

  void noteReady(std::int64_t now) {
    if (all_ready_) return;
    for (const Proc& p : procs_)
      if (p.decl->fcs_options && !health_->report(p.decl->name).ever_ready) return;
    all_ready_ = true;
    say("every node READY (fcs/health) " + number(static_cast<double>(now - t0_) * 1e-9) + " s after the start");
  }

  void printStatus() const {
    for (const Proc& p : procs_) {
      const NodeReport r = health_->report(p.decl->name);
      std::fprintf(stderr, "  %-28s %-9s %8llu steps %7.1f Hz  overruns %llu  rejected %llu%s\n", p.decl->name.c_str(),
                   !p.live ? (p.restart_at_ns ? "RESTART" : "ENDED") : r.received_ns ? runtime::nodeStateName(r.state) : "-",
                   static_cast<unsigned long long>(r.steps), r.period_mean_s > 0 ? 1.0 / r.period_mean_s : 0.0,
                   static_cast<unsigned long long>(r.overruns), static_cast<unsigned long long>(r.rejected),
                   p.restarts ? (" restarts " + std::to_string(p.restarts)).c_str() : "");
    }
  }

  std::string logOf(const Proc& p) const { return (o_.run_dir / (p.decl->name + ".log")).string(); }

  std::string pendingNames() const {
    std::string s;
    for (const Proc& p : procs_)
      if (p.live) s += (s.empty() ? "" : " ") + p.decl->name;
    return s;
  }

  Proc* find(pid_t pid) {
    for (Proc& p : procs_)
      if (p.pid == pid && p.live) return &p;
    return nullptr;
  }

  /// One SIGTERM to every live node, the source first (no sample after the others stopped),
  /// SIGKILL to those still up after the grace, or at once on a second SIGINT/SIGTERM; reaps
  /// them all. A node that has not reported on fcs/health yet may not have its SIGTERM handler
  /// (it would die with its shared-memory segments left): it gets up to 2 s to get there.
  /// Returns the names of the ones that had to be killed.
  std::vector<std::string> stopAll() {
    const int signals_before = g_signals.load();
    const auto hurry = [&] { return g_signals.load() > signals_before; };
    for (Proc& p : procs_) p.restart_at_ns = 0;
    for (const std::int64_t wait_until = monotonicNs() + kReadyGraceNs; monotonicNs() < wait_until && !hurry();) {
      bool all_reported = true;
      for (const Proc& p : procs_)
        all_reported = all_reported && (!p.live || !p.decl->fcs_options || health_->report(p.decl->name).received_ns);
      if (all_reported) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (auto p = procs_.rbegin(); p != procs_.rend(); ++p)
      if (p->live) kill(p->pid, SIGTERM);
    const std::int64_t deadline = monotonicNs() + static_cast<std::int64_t>(o_.stop_grace_s * 1e9);
    std::vector<std::string> killed;
    for (Proc& p : procs_) {
      if (!p.live) continue;
      int st = 0;
      while (waitpid(p.pid, &st, WNOHANG) == 0) {
        if (monotonicNs() > deadline || hurry()) {
          kill(p.pid, SIGKILL);
          waitpid(p.pid, &st, 0);
          say(p.decl->name + (hurry() ? " killed (SIGKILL) on a second signal"
                                      : " did not stop within " + number(o_.stop_grace_s) + " s of SIGTERM: killed (SIGKILL)") +
              ", see " + logOf(p));
          killed.push_back(p.decl->name);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      p.live = false;
      p.status = st;
    }
    writePids();
    return killed;
  }

  int fail(const std::string& msg, const Proc* p) {
    say(msg);
    if (p) std::fprintf(stderr, "--- last lines of %s:\n%s---\n", logOf(*p).c_str(), tail(logOf(*p), 8).c_str());
    stopAll();
    summary();
    return result(1, msg);
  }

  int stopOnSignal(int sig) {
    const char* name = sigabbrev_np(sig);
    say(std::string("SIG") + (name ? name : "?") + ": stopping the node set");
    for (Proc& p : procs_)
      if (p.restart_at_ns != 0) {
        say("respawn: " + p.decl->name + " (died as pid " + std::to_string(p.pid) + ") was waiting for restart " +
            std::to_string(p.streak) + ": not restarted, the set is stopping");
        p.ended = true;  // (its death was taken care of by --respawn: it does not make the stop unclean)
      }
    const std::vector<std::string> killed = stopAll();
    summary();
    bool clean = killed.empty();
    for (const Proc& p : procs_) clean = clean && (p.ended || (WIFEXITED(p.status) && WEXITSTATUS(p.status) == 0));
    if (o_.mode == "realtime" && !ends() && clean)
      return result(0, std::string("stopped on SIG") + (name ? name : "?") + ": every node exited 0; logs in " +
                           o_.run_dir.string());
    return result(128 + sig, std::string("interrupted by SIG") + (name ? name : "?") + "; logs in " + o_.run_dir.string());
  }

  int finishRun() {
    const std::string left = pendingNames();
    if (!left.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the last samples in flight
      say("the run ended; stopping " + left);
    }
    const std::vector<std::string> killed = stopAll();
    summary();
    if (!killed.empty()) return result(1, "the run ended but " + killed.front() + " did not stop within the grace: killed");
    for (const Proc& p : procs_)
      if (!p.ended && !(WIFEXITED(p.status) && WEXITSTATUS(p.status) == 0) && p.decl->role == Role::kFlight)
        return result(1, "the run ended but " + p.decl->name + " " + describeStatus(p.status) + " when stopped");
    std::string restarted;
    for (const Proc& p : procs_)
      if (p.restarts) restarted += (restarted.empty() ? "" : ", ") + p.decl->name + " " + std::to_string(p.restarts) + "x";
    return result(0, "node set finished: every node exited 0" + (restarted.empty() ? "" : " (restarted: " + restarted + ")") +
                         "; logs in " + o_.run_dir.string());
  }

  /// One line per node: how it ended, from its last fcs/health report and its exit status.
  void summary() const {
    std::fprintf(stderr, "fcs_launch: %-28s %-9s %9s %9s %9s %9s  %s\n", "node", "state", "steps", "rate Hz", "overruns",
                 "rejected", "ended");
    for (const Proc& p : procs_) {
      const NodeReport r = health_->report(p.decl->name);
      std::fprintf(stderr, "fcs_launch: %-28s %-9s %9llu %9.1f %9llu %9llu  %s%s\n", p.decl->name.c_str(),
                   r.received_ns ? runtime::nodeStateName(r.state) : "-", static_cast<unsigned long long>(r.steps),
                   r.period_mean_s > 0 ? 1.0 / r.period_mean_s : 0.0, static_cast<unsigned long long>(r.overruns),
                   static_cast<unsigned long long>(r.rejected), describeStatus(p.status).c_str(),
                   p.restarts ? (", restarted " + std::to_string(p.restarts) + "x").c_str() : "");
    }
  }

  /// The final word (success on stdout, else stderr), also kept in RUN/result.
  int result(int rc, const std::string& msg) {
    if (rc == 0) {
      std::printf("%s\n", msg.c_str());
      std::fflush(stdout);
      log_ << msg << "\n" << std::flush;
    } else {
      say(msg);
    }
    std::ofstream(o_.run_dir / "result") << rc << " " << msg << "\n";
    return rc;
  }

  const NodeSet& set_;
  const RunOptions& o_;
  std::deque<NodeDecl> standbys_;  // (a deque: the Procs point at its elements)
  std::vector<Proc> procs_;
  std::unique_ptr<HealthWatch> health_;
  std::ofstream log_;
  std::int64_t t0_ = 0;
  bool all_ready_ = false;
  bool source_done_ = false;
};

}  // namespace

int runNodeSet(const NodeSet& set, const RunOptions& options) { return Launcher(set, options).run(); }

}  // namespace fcs::launch
