#include "view.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

#include "fcs/runtime/convert.hpp"

namespace fcs::top {

namespace {

constexpr double kNsToS = 1e-9;

double secondsBetween(std::int64_t from_ns, std::int64_t to_ns) { return static_cast<double>(to_ns - from_ns) * kNsToS; }

/// A writer's publication rate over the window: header seq numbers over header stamps, so
/// neither delivery jitter nor samples this monitor lost change it (those are the gaps).
std::optional<double> writerRateHz(const WriterSeen& now, const WriterSeen* then) {
  const std::uint64_t seq0 = then ? then->seq : now.first_seq;
  const std::int64_t stamp0 = then ? then->stamp_ns : now.first_stamp_ns;
  if (now.seq <= seq0 || now.stamp_ns <= stamp0) return std::nullopt;
  return static_cast<double>(now.seq - seq0) / secondsBetween(stamp0, now.stamp_ns);
}

TopicRow topicRow(const std::string& name, const TopicSeen& now, const TopicSeen& then, std::int64_t now_ns,
                  double window_s) {
  TopicRow r;
  r.name = name;
  r.publishers = now.publishers;
  r.gaps = now.gaps;
  if (now.last_arrival_ns != 0) {
    r.age_s = secondsBetween(now.last_arrival_ns, now_ns);
    r.state = *r.age_s > kStaleAfterS ? "stale" : "live";
  }
  // The mean of the live writers' rates: a silent writer (killed, not yet unmatched) has none.
  double sum_hz = 0.0;
  int live = 0;
  for (const auto& [id, w] : now.writers) {
    if (secondsBetween(w.arrival_ns, now_ns) > kStaleAfterS) continue;
    const auto old = then.writers.find(id);
    if (const auto hz = writerRateHz(w, old == then.writers.end() ? nullptr : &old->second)) {
      sum_hz += *hz;
      ++live;
    }
  }
  r.rate_hz = live ? sum_hz / live : 0.0;
  r.bytes_per_s = window_s > 0.0 ? static_cast<double>(now.bytes - then.bytes) / window_s : 0.0;
  return r;
}

NodeRow nodeRow(const std::string& name, const NodeSeen& n, std::int64_t now_ns) {
  NodeRow r;
  r.name = name;
  if (n.mode) r.mode = runtime::controllerModeName(*n.mode);
  if (n.last_report_ns == 0) {  // (its controller status came first)
    r.state = "-";
    return r;
  }
  r.age_s = secondsBetween(n.last_report_ns, now_ns);
  r.lost = *r.age_s > kLostAfterS;
  r.state = r.lost ? "LOST" : runtime::nodeStateName(n.state);
  r.step_hz = n.period_mean_s > 0.0 ? 1.0 / n.period_mean_s : 0.0;
  r.lateness_max_ms = n.lateness_max_s * 1e3;
  r.overruns = n.overruns;
  r.stale_inputs = n.stale_inputs;
  r.rejected_samples = n.rejected_samples;
  return r;
}

std::string ageText(const std::optional<double>& age_s) {
  if (!age_s) return "-";
  if (*age_s >= 99.9995) return ">99s";  // the column holds 5 digits of ms
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f", *age_s * 1e3);
  return buf;
}

std::string bytesText(double bytes_per_s) {
  char buf[16];
  if (bytes_per_s < 1e4) std::snprintf(buf, sizeof buf, "%.0f", bytes_per_s);
  else if (bytes_per_s < 1e7) std::snprintf(buf, sizeof buf, "%.1fk", bytes_per_s * 1e-3);
  else std::snprintf(buf, sizeof buf, "%.1fM", bytes_per_s * 1e-6);
  return buf;
}

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[256];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

constexpr int kTopicWidth = 21;  // fcs/actuators/command, fcs/controller/status

}  // namespace

const char* sortLabel(SortKey k) {
  for (const SortKeyInfo& i : kSortKeys)
    if (i.sort == k) return i.label;
  return "?";
}

std::optional<SortKey> sortKeyOf(char key) {
  for (const SortKeyInfo& i : kSortKeys)
    if (i.key == key) return i.sort;
  return std::nullopt;
}

View Rows::update(Snapshot now) {
  if (history_.empty()) start_ns_ = now.taken_ns;
  // `then`: the newest snapshot at least a window old (the oldest one while there is none)
  while (history_.size() > 1 && secondsBetween(history_[1].taken_ns, now.taken_ns) >= kRateWindowS)
    history_.pop_front();
  View v;
  v.uptime_s = secondsBetween(start_ns_, now.taken_ns);
  const Snapshot empty{now.taken_ns, std::vector<TopicSeen>(now.topics.size()), {}};
  const Snapshot& then = history_.empty() ? empty : history_.front();
  const double window_s = history_.empty() ? 0.0 : secondsBetween(then.taken_ns, now.taken_ns);
  for (std::size_t i = 0; i < now.topics.size(); ++i)
    v.topics.push_back(topicRow(names_.at(i), now.topics[i], then.topics[i], now.taken_ns, window_s));
  for (const auto& [name, n] : now.nodes) v.nodes.push_back(nodeRow(name, n, now.taken_ns));  // (by name: a map)
  history_.push_back(std::move(now));
  return v;
}

void sortTopics(std::vector<TopicRow>& rows, SortKey key, bool reverse) {
  const auto figure = [key](const TopicRow& r) {
    switch (key) {
      case SortKey::kRate: return r.rate_hz;
      case SortKey::kGaps: return static_cast<double>(r.gaps);
      case SortKey::kAge: return r.age_s.value_or(1e300);  // never seen: the oldest
      case SortKey::kBytes: return r.bytes_per_s;
      case SortKey::kName: break;
    }
    return 0.0;
  };
  std::stable_sort(rows.begin(), rows.end(), [&](const TopicRow& a, const TopicRow& b) {
    if (key == SortKey::kName) return reverse ? b.name < a.name : a.name < b.name;
    return reverse ? figure(a) < figure(b) : figure(b) < figure(a);
  });
}

std::string topicHeader() {
  return format("%-*s %4s %7s %7s %6s %8s  %s", kTopicWidth, "TOPIC", "PUBS", "HZ/PUB", "GAPS", "AGE_MS", "BYTES/S",
                "STATE");
}

std::string topicLine(const TopicRow& r) {
  return format("%-*s %4d %7.1f %7llu %6s %8s  %s", kTopicWidth, r.name.c_str(), r.publishers, r.rate_hz,
                static_cast<unsigned long long>(r.gaps), ageText(r.age_s).c_str(), bytesText(r.bytes_per_s).c_str(),
                r.state);
}

int nodeNameWidth(const std::vector<NodeRow>& rows) {
  std::size_t w = 4;  // "NODE"
  for (const NodeRow& r : rows) w = std::max(w, r.name.size());
  return static_cast<int>(w);
}

std::string nodeHeader(int name_width) {
  return format("%-*s %-8s %-12s %7s %7s %7s %6s %6s", name_width, "NODE", "STATE", "MODE", "STEP_HZ", "LATE_MS",
                "OVERRUN", "REJECT", "AGE_MS");
}

std::string nodeLine(const NodeRow& r, int name_width) {
  if (r.state == "-" || r.lost)  // nothing of its own to show (before the first report) or nothing current
    return format("%-*s %-8s %-12s %7s %7s %7llu %6llu %6s", name_width, r.name.c_str(), r.state.c_str(),
                  r.mode.c_str(), "-", "-", static_cast<unsigned long long>(r.overruns),
                  static_cast<unsigned long long>(r.rejected_samples), ageText(r.age_s).c_str());
  return format("%-*s %-8s %-12s %7.1f %7.2f %7llu %6llu %6s", name_width, r.name.c_str(), r.state.c_str(),
                r.mode.c_str(), r.step_hz, r.lateness_max_ms, static_cast<unsigned long long>(r.overruns),
                static_cast<unsigned long long>(r.rejected_samples), ageText(r.age_s).c_str());
}

std::vector<std::string> plainLines(const View& v) {
  std::vector<std::string> out;
  for (const TopicRow& r : v.topics)
    out.push_back(format("t_s=%.1f topic=%s pubs=%d rate_hz=%.1f gaps=%llu age_ms=%s bytes_per_s=%.0f state=%s",
                         v.uptime_s, r.name.c_str(), r.publishers, r.rate_hz, static_cast<unsigned long long>(r.gaps),
                         r.age_s ? format("%.0f", *r.age_s * 1e3).c_str() : "-", r.bytes_per_s, r.state));
  for (const NodeRow& r : v.nodes)
    out.push_back(format("t_s=%.1f node=%s state=%s mode=%s step_hz=%.1f lateness_max_ms=%.3f overruns=%llu "
                         "stale_inputs=%llu rejected=%llu age_ms=%s",
                         v.uptime_s, r.name.c_str(), r.state.c_str(), r.mode.c_str(), r.step_hz, r.lateness_max_ms,
                         static_cast<unsigned long long>(r.overruns), static_cast<unsigned long long>(r.stale_inputs),
                         static_cast<unsigned long long>(r.rejected_samples),
                         r.age_s ? format("%.0f", *r.age_s * 1e3).c_str() : "-"));
  return out;
}

}  // namespace fcs::top
