#pragma once
// fcs_top's full-screen view on a terminal, with ncurses: the topic and node tables
// redrawn every refresh, keys read in between (q quits, n r g a b sort the topics).
#include <functional>
#include <optional>
#include <string>

#include "view.hpp"

namespace fcs::top {

struct ScreenOptions {
  double interval_s = 0.5;
  double duration_s = 0.0;  ///< stop after this long (0: until q or a signal)
  SortKey sort = SortKey::kName;
  std::string title;        ///< the first line's start, e.g. "fcs_top  domain 0"
  bool colour = true;       ///< colour allowed (NO_COLOR unset); used only when the terminal has colours
};

/// Runs the view until q, a signal (stopFlag) or the duration; returns the exit code (0).
/// Empty when ncurses cannot drive this terminal (its TERM unknown, or one without cursor
/// addressing such as dumb): the caller prints plain lines instead.
std::optional<int> runScreen(const std::function<View()>& refresh, const ScreenOptions& options);

}  // namespace fcs::top
