// fcs_top [--interval S] [--sort KEY] [--once] [--duration S]: a live view of a running set,
// like PX4's `uorb top` and htop. Per topic (kTopicTable): publishers, each writer's rate,
// gaps counted from header seq, age of the latest sample, bytes/s; per node (fcs/health):
// state, the controller's mode (from fcs/controller/status: fcs/health has none), step rate,
// wake-up lateness, overruns, rejected samples, and LOST once its reports stop.
//
// On a terminal: a full screen (ncurses), q quits, n r g a b sort the topics; colour only
// when the terminal has it and NO_COLOR is unset. Otherwise (a pipe, a file, --once, or a
// TERM ncurses cannot drive): plain key=value lines, one per topic and node, every refresh;
// --once listens 1 s (or --duration) and prints one snapshot.
//
// The DDS listeners only update Seen; the UI thread copies it once a refresh. Like
// fcs_topics it creates no writer, so it never shows up in its own tables.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "fcs/runtime/node.hpp"
#include "probes.hpp"
#include "screen.hpp"
#include "view.hpp"

using namespace fcs;
using namespace fcs::runtime;
using namespace fcs::top;

namespace {

constexpr double kOnceWindowS = 1.0;  // --once: long enough for 10 health reports and a rate

/// A hangup (the ssh session or the terminal went away) ends the view as SIGTERM does, so the
/// participant is deleted and its shared-memory files with it (the default action would leak them).
void onHangup(int) { stopFlag().store(true); }

/// no-color.org: NO_COLOR set to anything but "" turns colour off.
bool colourAllowed() {
  const char* v = std::getenv("NO_COLOR");
  return v == nullptr || *v == '\0';
}

/// Plain lines every interval until a signal or the duration; false when stdout failed.
bool printPlain(const std::function<View()>& take, Wakeup& wakeup, double interval_s, double duration_s,
                SortKey sort, bool once) {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval_s));
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration_s));
  auto next = start + period;
  take();  // the start of the first window the rates are measured over
  while (!stopFlag().load()) {
    const auto due = once ? end : std::min(next, duration_s > 0.0 ? end : Clock::time_point::max());
    if (Clock::now() < due) {
      wakeup.waitUntil(due);  // (a signal wakes it)
      continue;
    }
    View v = take();
    sortTopics(v.topics, sort, false);
    for (const std::string& line : plainLines(v)) std::printf("%s\n", line.c_str());
    if (std::fflush(stdout) != 0) return false;
    if (once || (duration_s > 0.0 && Clock::now() >= end)) break;
    next += period;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double interval_s = 0.5;
  bool once = false;
  std::string sort_name = "name";
  const auto options = [&](CLI::App& app) {
    app.add_option("--interval", interval_s, "refresh period [s] (default 0.5: 2 Hz)")->check(CLI::Range(0.1, 10.0));
    std::vector<std::string> keys;
    for (const SortKeyInfo& k : kSortKeys) keys.push_back(k.label);
    app.add_option("--sort", sort_name, "the topics' order at the start")->check(CLI::IsMember(keys));
    app.add_flag("--once", once, "listen 1 s (or --duration), print one snapshot as plain lines, exit");
    // The common --vehicle takes '*' (every vehicle) for monitors; fcs_top's node table is of one set.
    app.get_option("--vehicle")->check(CLI::Validator(
        [](const std::string& v) -> std::string {
          return v == kEveryVehicle ? "fcs_top shows one vehicle's set: give its name ('*' is for fcs_topics, "
                                      "which lists the topics of every vehicle)"
                                    : "";
        },
        "NAME"));
  };
  std::signal(SIGPIPE, SIG_IGN);  // a closed pipe ends the run where stdout is flushed
  return runNode("fcs_top", "a live view of a running set: topics and nodes", argc, argv, options,
                 [&](NodeContext& ctx) {
    std::signal(SIGHUP, onHangup);
    SortKey sort = SortKey::kName;
    for (const SortKeyInfo& k : kSortKeys)
      if (sort_name == k.label) sort = k.sort;
    std::vector<std::string> names;
    for (const TopicInfo& t : kTopicTable) names.emplace_back(t.name);
    Seen seen(names.size());
    Rows rows(names);
    const auto probes = probeEveryTopic(ctx.participant, seen);
    const auto take = [&] { return rows.update(seen.take(monotonicNs())); };

    // --duration is the common node option (a realtime run's length): here how long to watch.
    const double duration_s = ctx.options.duration_s;
    if (!once && isatty(STDOUT_FILENO) && isatty(STDIN_FILENO)) {
      ScreenOptions o;
      o.interval_s = interval_s;
      o.duration_s = duration_s;
      o.sort = sort;
      o.title = "fcs_top  domain " + std::to_string(ctx.options.domain) +
                (ctx.options.vehicle.empty() ? "" : "  vehicle " + ctx.options.vehicle);
      o.colour = colourAllowed();
      // The console log is stderr, the same terminal: silent while the screen owns it.
      const auto level = ctx.log->level();
      ctx.log->set_level(spdlog::level::off);
      const auto rc = runScreen(take, o);
      ctx.log->set_level(level);
      if (rc) return *rc;
      ctx.log->warn("cannot drive the terminal (TERM={}): plain lines instead",
                    std::getenv("TERM") ? std::getenv("TERM") : "");
    }
    const bool ok = printPlain(take, ctx.wakeup, interval_s, once && duration_s <= 0.0 ? kOnceWindowS : duration_s,
                               sort, once);
    return ok ? 0 : 1;
  }, NodeRole::kMonitor);
}
