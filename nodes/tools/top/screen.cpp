#include "screen.hpp"

#include <curses.h>
#include <term.h>

#include <chrono>
#include <cstdio>

#include "fcs/runtime/node.hpp"

namespace fcs::top {

namespace {

using Clock = std::chrono::steady_clock;

enum Pair : short { kRed = 1, kYellow, kGreen };

static_assert(kStaleAfterS == kLostAfterS, "the legend gives one threshold for both");

/// Draws into stdscr: rows past the bottom are left out, columns past the right edge cut.
class Painter {
 public:
  explicit Painter(bool colour) : colour_(colour) {}
  void line(const std::string& text, attr_t attr = A_NORMAL) {
    if (y_ >= LINES) return;
    attrset(attr);
    mvaddnstr(y_++, 0, text.c_str(), COLS);
    attrset(A_NORMAL);
  }
  void skip() { ++y_; }
  /// A warning (stale topic, degraded node) and an alarm (lost node): coloured where the
  /// terminal has colours and colour is allowed, else bold and reverse video (ssh to a vt100).
  attr_t warning() const { return colour_ ? COLOR_PAIR(kYellow) : A_BOLD; }
  attr_t alarm() const { return colour_ ? COLOR_PAIR(kRed) | A_BOLD : A_REVERSE | A_BOLD; }
  attr_t good() const { return colour_ ? COLOR_PAIR(kGreen) : A_NORMAL; }

 private:
  bool colour_;
  int y_ = 0;
};

std::string sortHelp(SortKey current, bool reverse) {
  std::string keys;
  for (const SortKeyInfo& k : kSortKeys) keys += std::string(keys.empty() ? "" : " ") + k.key + " " + k.label;
  return "sort: " + std::string(sortLabel(current)) + (reverse ? " (reversed)" : "") + "   keys: " + keys +
         " (again: reverse)  q quit";
}

void draw(const View& view, const ScreenOptions& o, SortKey sort, bool reverse, bool colour) {
  erase();
  Painter p(colour);
  char up[64];
  std::snprintf(up, sizeof up, "  up %.1f s  every %.1f s", view.uptime_s, o.interval_s);
  p.line(o.title + up, A_BOLD);
  p.line(sortHelp(sort, reverse));
  p.skip();
  p.line(topicHeader(), A_REVERSE);
  for (const TopicRow& r : view.topics)
    p.line(topicLine(r), std::string(r.state) == "stale" ? p.warning() : A_NORMAL);
  p.skip();
  const int width = nodeNameWidth(view.nodes);
  p.line(nodeHeader(width), A_REVERSE);
  if (view.nodes.empty()) p.line("(no fcs/health report yet)");
  for (const NodeRow& r : view.nodes)
    p.line(nodeLine(r, width), r.lost ? p.alarm() : r.state == "DEGRADED" ? p.warning()
                                                  : r.state == "RUNNING"    ? p.good()
                                                                            : A_NORMAL);
  p.skip();
  char legend[96];
  p.line("HZ/PUB: each live writer's rate (header seq/stamp), averaged; GAPS: header seq numbers missed");
  std::snprintf(legend, sizeof legend, "stale, LOST: no sample, no fcs/health for %.1f s; MODE: fcs/controller/status",
                kStaleAfterS);
  p.line(legend);
  refresh();
}

}  // namespace

std::optional<int> runScreen(const std::function<View()>& take, const ScreenOptions& o) {
  SCREEN* screen = newterm(nullptr, stdout, stdin);
  if (!screen) return std::nullopt;
  set_term(screen);
  // A terminal that cannot place the cursor (TERM=dumb) would show the screen as one run-on line.
  const char* cup = tigetstr(const_cast<char*>("cup"));
  if (cup == nullptr || cup == reinterpret_cast<char*>(-1)) {
    endwin();
    delscreen(screen);
    return std::nullopt;
  }
  cbreak();
  noecho();
  keypad(stdscr, TRUE);
  curs_set(0);
  const bool colour = o.colour && has_colors();
  if (colour) {
    start_color();
    use_default_colors();
    init_pair(kRed, COLOR_RED, -1);
    init_pair(kYellow, COLOR_YELLOW, -1);
    init_pair(kGreen, COLOR_GREEN, -1);
  }
  SortKey sort = o.sort;
  bool reverse = false;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.interval_s));
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.duration_s));
  auto next = start;
  View view;
  bool quit = false;
  while (!quit && !runtime::stopFlag().load() && (o.duration_s <= 0.0 || Clock::now() < end)) {
    if (Clock::now() >= next) {
      view = take();
      next += period;
      if (next < Clock::now()) next = Clock::now() + period;  // (a stalled terminal: no burst of refreshes)
      sortTopics(view.topics, sort, reverse);
      draw(view, o, sort, reverse, colour);
    }
    // Keys until the next refresh; a signal ends the wait (EINTR: getch gives ERR).
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now()).count();
    timeout(static_cast<int>(std::max<long long>(1, wait)));
    const int ch = getch();
    if (ch == 'q' || ch == 'Q') {
      quit = true;
    } else if (ch == KEY_RESIZE) {
      draw(view, o, sort, reverse, colour);
    } else if (ch != ERR && ch < 128) {
      if (const auto key = sortKeyOf(static_cast<char>(ch))) {
        reverse = *key == sort ? !reverse : false;
        sort = *key;
        sortTopics(view.topics, sort, reverse);
        draw(view, o, sort, reverse, colour);
      }
    }
  }
  endwin();
  delscreen(screen);
  return 0;
}

}  // namespace fcs::top
