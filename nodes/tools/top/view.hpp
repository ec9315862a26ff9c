#pragma once
// fcs_top's rows, from the snapshots of what was seen: rates over the last second, the
// lost and stale verdicts, sorting, and the text of each row (the screen's table and the
// plain key=value lines of a pipe). No DDS and no terminal: tested by itself.
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "seen.hpp"

namespace fcs::top {

/// A node is lost once no fcs/health came for this long: 4 of its 10 Hz reports missing.
/// With a refresh period of 0.5 s the screen shows it at most 0.9 s after its last report.
inline constexpr double kLostAfterS = 0.4;
/// A topic is stale once no sample came for this long (4 periods of the slowest, fcs/health).
inline constexpr double kStaleAfterS = 0.4;
/// Rates and bytes/s are measured over the snapshots of about this long.
inline constexpr double kRateWindowS = 1.0;

struct TopicRow {
  std::string name;
  int publishers = 0;
  double rate_hz = 0.0;              ///< mean over its live writers of each one's publication rate (header seq/stamp)
  std::uint64_t gaps = 0;
  std::optional<double> age_s;       ///< of its latest sample (none yet: empty)
  double bytes_per_s = 0.0;
  const char* state = "-";           ///< "-" no sample yet, "live", "stale"
};

struct NodeRow {
  std::string name;
  std::string state;                 ///< its fcs/health state, "LOST" when silent, "-" before its first report
  bool lost = false;
  std::string mode = "-";            ///< the controller's mode (fcs/controller/status), "-" for the others
  double step_hz = 0.0;              ///< 1 / its mean step period
  double lateness_max_ms = 0.0;      ///< worst timer wake-up lateness since the previous refresh
  std::uint64_t overruns = 0, stale_inputs = 0, rejected_samples = 0;
  std::optional<double> age_s;       ///< of its latest report
};

struct View {
  double uptime_s = 0.0;
  std::vector<TopicRow> topics;
  std::vector<NodeRow> nodes;
};

enum class SortKey { kName, kRate, kGaps, kAge, kBytes };

/// The sort keys on screen: key, what it sorts the topics by.
struct SortKeyInfo {
  char key;
  SortKey sort;
  const char* label;
};
inline constexpr SortKeyInfo kSortKeys[] = {
    {'n', SortKey::kName, "name"}, {'r', SortKey::kRate, "rate"}, {'g', SortKey::kGaps, "gaps"},
    {'a', SortKey::kAge, "age"},   {'b', SortKey::kBytes, "bytes"},
};
const char* sortLabel(SortKey k);
std::optional<SortKey> sortKeyOf(char key);

/// Keeps the snapshots of the last kRateWindowS and turns each new one into a View.
class Rows {
 public:
  explicit Rows(std::vector<std::string> topic_names) : names_(std::move(topic_names)) {}
  View update(Snapshot now);

 private:
  std::vector<std::string> names_;
  std::deque<Snapshot> history_;  ///< oldest first: the newest one at least a window old, and every one since
  std::int64_t start_ns_ = 0;
};

/// Topics by `key`: names ascending, figures descending (reversed when `reverse`); nodes stay by name.
void sortTopics(std::vector<TopicRow>& rows, SortKey key, bool reverse);

/// The screen's table: a header line, then one line per row (fixed columns, ASCII).
std::string topicHeader();
std::string topicLine(const TopicRow& r);
/// The node table's name column fits the longest name (fcs_controller_node_standby is 27).
int nodeNameWidth(const std::vector<NodeRow>& rows);
std::string nodeHeader(int name_width);
std::string nodeLine(const NodeRow& r, int name_width);

/// One key=value line per topic and node, each beginning with "t_s=<uptime>", for a pipe.
std::vector<std::string> plainLines(const View& v);

}  // namespace fcs::top
