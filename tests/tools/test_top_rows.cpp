// fcs_top's rows from what its listeners saw (nodes/tools/top/seen.hpp, view.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "seen.hpp"
#include "view.hpp"

using namespace fcs;
using namespace fcs::top;

namespace {

constexpr std::int64_t kMs = 1'000'000;  // ns
constexpr std::int64_t kS = 1000 * kMs;

WriterId writer(std::uint8_t n) {
  WriterId w{};
  w[0] = n;
  return w;
}

msg::NodeHealth report(const std::string& node, msg::NodeState state, double lateness_s = 0.0) {
  msg::NodeHealth m;
  m.node(node);
  m.state(state);
  m.period_mean_s(0.005);
  m.lateness_max_s(lateness_s);
  m.overruns(3);
  m.rejected_samples(7);
  return m;
}

/// Topic 0 of a one-topic Seen, published by w at `hz` from seq 1, stamps on the writer's clock
/// (t0 on the monitor's), each arriving `jitter(k)` late.
template <class Jitter>
void publish(Seen& seen, const WriterId& w, double hz, int samples, std::int64_t t0, Jitter jitter) {
  const auto period = static_cast<std::int64_t>(1e9 / hz);
  for (int k = 0; k < samples; ++k)
    seen.sample(0, w, static_cast<std::uint64_t>(k + 1), 5'000 * kS + k * period, 100, t0 + k * period + jitter(k));
}

}  // namespace

TEST(TopRows, GapsAreTheSeqNumbersSkippedByOneWriterAndNotANewWritersStart) {
  Seen seen(1);
  for (std::uint64_t seq : {1, 2, 5, 5, 4, 6}) seen.sample(0, writer(1), seq, 0, 10, 1);  // 3, 4 missed; 5 again, 4 late
  for (std::uint64_t seq : {100, 101}) seen.sample(0, writer(2), seq, 0, 10, 1);           // joined late: no gap
  const Snapshot s = seen.take(2);
  EXPECT_EQ(s.topics[0].gaps, 2u);
  EXPECT_EQ(s.topics[0].samples, 8u);
  EXPECT_EQ(s.topics[0].writers.at(writer(1)).seq, 6u);
}

TEST(TopRows, TheRateIsEachWritersPublicationRateWhateverTheDeliveryJitter) {
  Seen seen(1);
  Rows rows({"fcs/clock"});
  rows.update(seen.take(0));
  // 200 Hz for 1 s, delivered with up to 4 ms of jitter, bursts included
  publish(seen, writer(1), 200.0, 200, 0, [](int k) { return (k % 7) * 600'000; });
  const View v = rows.update(seen.take(1 * kS));
  ASSERT_EQ(v.topics.size(), 1u);
  EXPECT_NEAR(v.topics[0].rate_hz, 200.0, 1e-9);
  EXPECT_NEAR(v.topics[0].bytes_per_s, 200 * 100.0, 1e-9);  // 200 samples of 100 bytes in the 1 s window
  EXPECT_STREQ(v.topics[0].state, "live");
}

TEST(TopRows, TheRateOfATopicOfSeveralWritersIsPerWriter) {
  Seen seen(1);
  Rows rows({"fcs/health"});
  rows.update(seen.take(0));
  for (std::uint8_t n = 1; n <= 5; ++n) publish(seen, writer(n), 10.0, 10, n * kMs, [](int) { return 0; });
  EXPECT_NEAR(rows.update(seen.take(1 * kS)).topics[0].rate_hz, 10.0, 1e-9);
}

TEST(TopRows, ASilentTopicIsStaleAndItsRateZeroAfterItsThreshold) {
  Seen seen(1);
  Rows rows({"fcs/estimate"});
  rows.update(seen.take(0));
  publish(seen, writer(1), 200.0, 100, 0, [](int) { return 0; });  // the last at 0.495 s
  const std::int64_t last = 495 * kMs;
  const View fresh = rows.update(seen.take(last + static_cast<std::int64_t>(kStaleAfterS * 1e9) - kMs));
  EXPECT_STREQ(fresh.topics[0].state, "live");
  EXPECT_GT(fresh.topics[0].rate_hz, 199.0);
  const View old = rows.update(seen.take(last + static_cast<std::int64_t>(kStaleAfterS * 1e9) + kMs));
  EXPECT_STREQ(old.topics[0].state, "stale");
  EXPECT_EQ(old.topics[0].rate_hz, 0.0);
  ASSERT_TRUE(old.topics[0].age_s);
  EXPECT_NEAR(*old.topics[0].age_s, kStaleAfterS + 1e-3, 1e-9);
}

TEST(TopRows, ATopicNeverSeenHasNoAgeAndNoState) {
  Seen seen(1);
  Rows rows({"fcs/noise/faults"});
  const View v = rows.update(seen.take(3 * kS));
  EXPECT_FALSE(v.topics[0].age_s);
  EXPECT_STREQ(v.topics[0].state, "-");
  EXPECT_NE(topicLine(v.topics[0]).find(" -"), std::string::npos);
}

TEST(TopRows, ANodeIsLostOnceItsReportsStopForTheThreshold) {
  Seen seen(0);
  Rows rows({});
  seen.health(report("fcs_ekf_node", msg::NODE_RUNNING), 1 * kS);
  const auto at = [&](double after_s) { return rows.update(seen.take(1 * kS + static_cast<std::int64_t>(after_s * 1e9))); };
  View v = at(kLostAfterS - 0.001);
  ASSERT_EQ(v.nodes.size(), 1u);
  EXPECT_EQ(v.nodes[0].state, "RUNNING");
  EXPECT_FALSE(v.nodes[0].lost);
  EXPECT_NEAR(v.nodes[0].step_hz, 200.0, 1e-9);
  EXPECT_EQ(v.nodes[0].overruns, 3u);
  EXPECT_EQ(v.nodes[0].rejected_samples, 7u);
  v = at(kLostAfterS + 0.001);
  EXPECT_EQ(v.nodes[0].state, "LOST");
  EXPECT_TRUE(v.nodes[0].lost);
  EXPECT_NE(nodeLine(v.nodes[0], nodeNameWidth(v.nodes)).find("LOST"), std::string::npos);
  seen.health(report("fcs_ekf_node", msg::NODE_STARTING), 2 * kS);  // restarted: back, reporting anew
  EXPECT_EQ(rows.update(seen.take(2 * kS + kMs)).nodes[0].state, "STARTING");
}

TEST(TopRows, LatenessIsTheWorstReportedSinceThePreviousRefresh) {
  Seen seen(0);
  Rows rows({});
  for (double l : {0.001, 0.003, 0.002}) seen.health(report("fcs_plant_node", msg::NODE_RUNNING, l), 1 * kS);
  EXPECT_NEAR(rows.update(seen.take(1 * kS)).nodes[0].lateness_max_ms, 3.0, 1e-12);
  seen.health(report("fcs_plant_node", msg::NODE_RUNNING, 0.0005), 1 * kS);
  EXPECT_NEAR(rows.update(seen.take(1 * kS)).nodes[0].lateness_max_ms, 0.5, 1e-12);
}

TEST(TopRows, TheControllersModeIsOnItsOwnRowOnly) {
  Seen seen(0);
  Rows rows({});
  seen.health(report("fcs_controller_node", msg::NODE_DEGRADED), 1 * kS);
  seen.health(report("fcs_ekf_node", msg::NODE_RUNNING), 1 * kS);
  seen.controllerMode("fcs_controller_node", msg::MODE_DEGRADED_RAW);
  const View v = rows.update(seen.take(1 * kS));
  ASSERT_EQ(v.nodes.size(), 2u);
  EXPECT_EQ(v.nodes[0].name, "fcs_controller_node");
  EXPECT_EQ(v.nodes[0].mode, "DEGRADED_RAW");
  EXPECT_EQ(v.nodes[1].mode, "-");
}

TEST(TopRows, SortKeysOrderTheTopicsAndTheSameKeyAgainReverses) {
  std::vector<TopicRow> rows(3);
  const auto row = [](const char* name, double hz, std::uint64_t gaps, double bytes, std::optional<double> age) {
    TopicRow r;
    r.name = name, r.rate_hz = hz, r.gaps = gaps, r.bytes_per_s = bytes, r.age_s = age;
    return r;
  };
  rows[0] = row("b", 10, 5, 1, 0.1);
  rows[1] = row("a", 200, 0, 3, 0.001);
  rows[2] = row("c", 0, 1, 2, std::nullopt);  // never seen: the oldest
  const auto names = [&] {
    std::string s;
    for (const TopicRow& r : rows) s += r.name;
    return s;
  };
  const auto sorted = [&](SortKey key, bool reverse) {
    sortTopics(rows, key, reverse);
    return names();
  };
  EXPECT_EQ(sorted(SortKey::kName, false), "abc");
  EXPECT_EQ(sorted(SortKey::kName, true), "cba");
  EXPECT_EQ(sorted(SortKey::kRate, false), "abc");  // figures: the largest first
  EXPECT_EQ(sorted(SortKey::kRate, true), "cba");
  EXPECT_EQ(sorted(SortKey::kGaps, false), "bca");
  EXPECT_EQ(sorted(SortKey::kAge, false), "cba");
  EXPECT_EQ(sorted(SortKey::kBytes, false), "acb");
  for (const SortKeyInfo& k : kSortKeys) EXPECT_EQ(sortKeyOf(k.key), k.sort);
  EXPECT_FALSE(sortKeyOf('x'));
}

TEST(TopRows, PlainLinesNameEveryFigure) {
  Seen seen(1);
  Rows rows({"fcs/clock"});
  seen.health(report("fcs_plant_node", msg::NODE_RUNNING, 0.00025), 1 * kS);
  const std::vector<std::string> lines = plainLines(rows.update(seen.take(1 * kS + 40 * kMs)));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "t_s=0.0 topic=fcs/clock pubs=0 rate_hz=0.0 gaps=0 age_ms=- bytes_per_s=0 state=-");
  EXPECT_EQ(lines[1], "t_s=0.0 node=fcs_plant_node state=RUNNING mode=- step_hz=200.0 lateness_max_ms=0.250 "
                      "overruns=3 stale_inputs=0 rejected=7 age_ms=40");
}

TEST(TopRows, TheTablesFitAnEightyColumnTerminal) {
  Seen seen(0);
  Rows rows({});
  seen.health(report("fcs_controller_node", msg::NODE_RUNNING), 1 * kS);
  seen.controllerMode("fcs_controller_node", msg::MODE_DEGRADED_RAW);
  const View v = rows.update(seen.take(1 * kS));
  TopicRow t;
  t.name = "fcs/controller/status";
  t.gaps = 1234567, t.rate_hz = 1234.5, t.bytes_per_s = 9.99e6, t.age_s = 12.0;
  const int width = nodeNameWidth(v.nodes);
  for (const std::string& line : {topicHeader(), topicLine(t), nodeHeader(width), nodeLine(v.nodes[0], width)})
    EXPECT_LE(line.size(), 80u) << line;
}
