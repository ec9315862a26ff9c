// fcs::core promises that step() allocates nothing (core/CMakeLists.txt,
// closed_loop.hpp). These tests run the paper scenario under the counting
// operator new/delete of alloc_hooks.cpp and require zero heap events per step
// once warmed up, for ClosedLoop and for each component on its own inputs.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <new>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "fcs/core/closed_loop.hpp"

namespace fcs {
// Readable parameter in gtest failure messages.
inline void PrintTo(ControllerFeed feed, std::ostream* os) { *os << (feed == ControllerFeed::kEkf ? "EKF in" : "EKF out"); }
}  // namespace fcs

namespace {

using fcs::ClosedLoop;
using fcs::ClosedLoopConfig;
using fcs::ClosedLoopSample;
using fcs::ControllerFeed;
using fcs::alloc_test::AllocationCounter;

constexpr std::int64_t kWarmUpSteps = 10;  // uncounted: first EKF/controller samples initialise

// Keeps test allocations observable, so the compiler cannot elide them.
void* volatile g_sink = nullptr;

/// Heap events of one counted region and the first step that had any.
struct Tally {
  std::uint64_t news = 0, deletes = 0, mallocs = 0, frees = 0;
  std::int64_t counted_steps = 0;
  std::int64_t first_bad_step = -1;
  double first_t_s = -1.0, last_t_s = -1.0;

  void add(const AllocationCounter& c, std::int64_t step, double t_s) {
    news += c.allocations();
    deletes += c.deallocations();
    mallocs += c.mallocs();
    frees += c.frees();
    if (c.total() != 0 && first_bad_step < 0) first_bad_step = step;
    if (counted_steps++ == 0) first_t_s = t_s;
    last_t_s = t_s;
  }
  std::uint64_t total() const { return news + deletes + mallocs + frees; }
  std::string describe() const {
    std::ostringstream os;
    os << "new " << news << ", delete " << deletes << ", malloc-family " << mallocs << ", free " << frees
       << " over " << counted_steps << " steps [" << first_t_s << " s, " << last_t_s << " s]";
    if (first_bad_step >= 0) os << "; first at step " << first_bad_step;
    return os.str();
  }
};

/// The counted window must span the noise switch-on and be long enough.
void expectWindowSpansNoiseSwitchOn(const Tally& t, const ClosedLoopConfig& cfg) {
  EXPECT_GE(t.counted_steps, 3000);
  EXPECT_LT(t.first_t_s, cfg.noise.switch_on_s);
  EXPECT_GT(t.last_t_s, cfg.noise.switch_on_s);
}

ClosedLoopConfig paperConfig(ControllerFeed feed) {
  ClosedLoopConfig cfg;  // defaults: the paper scenario
  cfg.feed = feed;
  return cfg;
}

// --- the hook itself ----------------------------------------------------------

TEST(AllocationHook, CounterSeesAVectorAllocation) {
  const AllocationCounter c;
  {
    std::vector<double> v(100, 1.0);
    g_sink = v.data();
  }
  EXPECT_EQ(c.allocations(), 1u);
  EXPECT_EQ(c.deallocations(), 1u);
}

TEST(AllocationHook, CounterSeesArrayAlignedAndNothrowNew) {
  struct alignas(64) Overaligned {
    double d[8];
  };
  const AllocationCounter c;
  {
    std::unique_ptr<double[]> array(new double[16]);
    g_sink = array.get();
    std::unique_ptr<Overaligned> aligned(new Overaligned);  // operator new(size_t, align_val_t)
    g_sink = aligned.get();
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(aligned.get()) % 64u, 0u);
    std::unique_ptr<int> nothrow(new (std::nothrow) int(3));
    g_sink = nothrow.get();
  }
  EXPECT_EQ(c.allocations(), 3u);
  EXPECT_EQ(c.deallocations(), 3u);
}

TEST(AllocationHook, MallocCounterSeesAnEigenDynamicAllocation) {
  if (!fcs::alloc_test::mallocHooked()) GTEST_SKIP() << "fcs_core is not static; malloc is not wrapped";
  const AllocationCounter c;
  {
    Eigen::VectorXd v = Eigen::VectorXd::Ones(100);  // Eigen calls std::malloc, not operator new
    g_sink = v.data();
  }
  EXPECT_GE(c.mallocs(), 1u);
  EXPECT_GE(c.frees(), 1u);
  EXPECT_EQ(c.allocations(), 0u);
}

TEST(AllocationHook, CounterSeesAnAllocationInsideCore) {
  // classifyModes sorts the lateral roots into std::vectors: proves the
  // replacement also binds operator new calls compiled into fcs_core.
  const ClosedLoop loop(paperConfig(ControllerFeed::kEkf));
  const fcs::Airframe airframe(loop.config().plant.airframe, loop.config().plant.scale);
  const fcs::Linearization lin = fcs::linearize(airframe, loop.trim());
  const AllocationCounter c;
  const fcs::Modes modes = fcs::classifyModes(lin.A);
  g_sink = const_cast<fcs::Modes*>(&modes);
  EXPECT_GT(c.allocations(), 0u);
  EXPECT_EQ(c.allocations(), c.deallocations());
}

// --- zero allocation per step, both feeds --------------------------------------

class ZeroAllocation : public ::testing::TestWithParam<ControllerFeed> {};

TEST_P(ZeroAllocation, ClosedLoopStepAllocatesNothingAfterWarmUp) {
  const ClosedLoopConfig cfg = paperConfig(GetParam());
  ClosedLoop loop(cfg);
  for (std::int64_t k = 0; k < kWarmUpSteps; ++k) loop.step();
  Tally tally;
  while (!loop.done()) {
    const AllocationCounter c;
    const ClosedLoopSample& s = loop.step();
    tally.add(c, s.truth.step, s.truth.t_s);
  }
  expectWindowSpansNoiseSwitchOn(tally, cfg);
  EXPECT_EQ(tally.total(), 0u) << tally.describe();
}

/// Inputs of each component over the counted window, recorded from a real
/// ClosedLoop, and copies of the components as they were when it began.
struct ComponentReplay {
  fcs::Plant plant;
  fcs::NoiseInjector noise;
  fcs::Ekf ekf;
  fcs::DtibsController controller;
  std::vector<fcs::Vec3> delta_cmd;
  std::vector<fcs::SensorSample> clean, measured;
  std::vector<fcs::DtibsInput> ctrl_in;
  std::vector<fcs::PlantTruth> truth;  // step index and time of each sample

  explicit ComponentReplay(const ClosedLoop& loop)
      : plant(loop.plant()), noise(loop.noise()), ekf(loop.ekf()), controller(loop.controller()) {}
};

ComponentReplay recordAfterWarmUp(const ClosedLoopConfig& cfg) {
  ClosedLoop loop(cfg);
  for (std::int64_t k = 0; k < kWarmUpSteps; ++k) loop.step();
  ComponentReplay r(loop);
  while (!loop.done()) {
    const ClosedLoopSample& s = loop.step();
    r.truth.push_back(s.truth);
    r.clean.push_back(s.clean);
    r.measured.push_back(s.measured);
    r.ctrl_in.push_back(s.controller_input);
    r.delta_cmd.push_back(s.control.delta_cmd);
  }
  return r;
}

/// Steps one component through its recorded closed-loop inputs, counting each step.
template <class Component, class Input>
Tally countSteps(Component& component, const std::vector<Input>& inputs, const ComponentReplay& r,
                 const ClosedLoopConfig& cfg) {
  Tally tally;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const AllocationCounter c;
    component.step(inputs[k]);
    tally.add(c, r.truth[k].step, r.truth[k].t_s);
  }
  expectWindowSpansNoiseSwitchOn(tally, cfg);
  return tally;
}

TEST_P(ZeroAllocation, PlantStepAllocatesNothingAfterWarmUp) {
  const ClosedLoopConfig cfg = paperConfig(GetParam());
  ComponentReplay r = recordAfterWarmUp(cfg);
  const Tally t = countSteps(r.plant, r.delta_cmd, r, cfg);
  EXPECT_EQ(t.total(), 0u) << t.describe();
}

TEST_P(ZeroAllocation, NoiseInjectorStepAllocatesNothingAfterWarmUp) {
  const ClosedLoopConfig cfg = paperConfig(GetParam());
  ComponentReplay r = recordAfterWarmUp(cfg);
  const Tally t = countSteps(r.noise, r.clean, r, cfg);
  EXPECT_EQ(t.total(), 0u) << t.describe();
}

TEST_P(ZeroAllocation, EkfStepAllocatesNothingAfterWarmUp) {
  const ClosedLoopConfig cfg = paperConfig(GetParam());
  ComponentReplay r = recordAfterWarmUp(cfg);
  const Tally t = countSteps(r.ekf, r.measured, r, cfg);
  EXPECT_EQ(t.total(), 0u) << t.describe();
}

TEST_P(ZeroAllocation, DtibsControllerStepAllocatesNothingAfterWarmUp) {
  const ClosedLoopConfig cfg = paperConfig(GetParam());
  ComponentReplay r = recordAfterWarmUp(cfg);
  const Tally t = countSteps(r.controller, r.ctrl_in, r, cfg);
  EXPECT_EQ(t.total(), 0u) << t.describe();
}

std::string feedName(const ::testing::TestParamInfo<ControllerFeed>& param) {
  return param.param == ControllerFeed::kEkf ? "EkfIn" : "EkfOut";
}

INSTANTIATE_TEST_SUITE_P(PaperScenario, ZeroAllocation,
                         ::testing::Values(ControllerFeed::kEkf, ControllerFeed::kRaw), feedName);

}  // namespace
