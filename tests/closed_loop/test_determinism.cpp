// Determinism: a seed fixes the run bit for bit, and the golden trace in
// tests/golden/ flags any change in behaviour of the paper scenario.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "harness.hpp"

namespace fcs::test {
namespace {

std::vector<double> flatten(const ClosedLoopSample& s) {
  std::vector<double> v;
  for (int i = 0; i < 12; ++i) v.push_back(s.truth.x[i]);
  for (int i = 0; i < 3; ++i) v.push_back(s.truth.surface_rad[i]);
  for (int i = 0; i < ch::kCount; ++i) v.push_back(s.measured.y[i]);
  for (int i = 0; i < 5; ++i) v.push_back(s.estimate.x_hat[i]);
  for (int i = 0; i < 3; ++i) v.push_back(s.control.delta_cmd[i]);
  return v;
}

bool bitIdentical(const std::vector<ClosedLoopSample>& a, const std::vector<ClosedLoopSample>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (flatten(a[k]) != flatten(b[k])) return false;  // exact comparison of doubles
  return true;
}

ClosedLoopHarness runFor(std::uint64_t seed, ControllerFeed feed, double seconds) {
  ClosedLoopConfig c = paperConfig(feed);
  c.noise.seed = seed;
  ClosedLoopHarness h(c);
  h.runSeconds(seconds);
  return h;
}

TEST(Determinism, SameSeedGivesBitIdenticalTrace) {
  for (ControllerFeed feed : {ControllerFeed::kEkf, ControllerFeed::kRaw}) {
    const ClosedLoopHarness a = runFor(7, feed, 20.0);
    const ClosedLoopHarness b = runFor(7, feed, 20.0);
    EXPECT_TRUE(bitIdentical(a.samples(), b.samples()));
  }
}

TEST(Determinism, DifferentSeedChangesTheNoiseAfterSwitchOn) {
  const ClosedLoopHarness a = runFor(7, ControllerFeed::kEkf, 13.0);
  const ClosedLoopHarness b = runFor(8, ControllerFeed::kEkf, 13.0);
  // Identical before the noise switches on at 12 s, different after.
  const std::size_t k12 = 12 * 200;
  EXPECT_EQ(flatten(a.samples()[k12 - 1]), flatten(b.samples()[k12 - 1]));
  EXPECT_NE(flatten(a.samples().back()), flatten(b.samples().back()));
}

// Golden trace: every 0.5 s of the EKF-in paper run, key signals at %.17g.
// Regenerate deliberately with FCS_UPDATE_GOLDEN=1 and explain the change in the commit.
TEST(GoldenTrace, PaperScenarioEkfInMatchesTheRecordedTrace) {
  const std::string path = std::string(FCS_GOLDEN_DIR) + "/paper_ekf_in_2hz.csv";
  ClosedLoopHarness h(paperConfig(ControllerFeed::kEkf));
  h.runToEnd();
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < h.samples().size(); k += 100) {
    const ClosedLoopSample& s = h.samples()[k];
    rows.push_back({s.truth.t_s, s.truth.x[rb::kPhi], s.truth.alpha_rad, s.truth.beta_rad, s.truth.x[rb::kP],
                    s.truth.x[rb::kQ], s.truth.x[rb::kR], s.truth.V_mps, s.estimate.x_hat[0], s.estimate.x_hat[1],
                    s.control.delta_cmd[0], s.control.delta_cmd[1], s.control.delta_cmd[2]});
  }
  const char* header = "t_s,phi,alpha,beta,p,q,r,V,est_alpha,est_beta,cmd_da,cmd_de,cmd_dr";
  if (std::getenv("FCS_UPDATE_GOLDEN")) {
    std::ofstream out(path);
    out << header << "\n";
    char buf[64];
    for (const auto& r : rows) {
      for (std::size_t i = 0; i < r.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%.17g", r[i]);
        out << (i ? "," : "") << buf;
      }
      out << "\n";
    }
    GTEST_SKIP() << "golden trace rewritten: " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << "missing golden trace " << path << " (run with FCS_UPDATE_GOLDEN=1 to create it)";
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, header);
  std::size_t k = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(k, rows.size());
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t i = 0; std::getline(ss, cell, ','); ++i) {
      const double expected = std::stod(cell);
      // Tight enough to flag any change of behaviour, loose enough for last-bit libm noise.
      EXPECT_NEAR(rows[k][i], expected, 1e-9 * (1.0 + std::abs(expected))) << "row " << k << " column " << i;
    }
    ++k;
  }
  EXPECT_EQ(k, rows.size());
}

}  // namespace
}  // namespace fcs::test
