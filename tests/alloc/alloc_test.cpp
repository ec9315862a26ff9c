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

/// ClosedLoop::step() spelled out on separate components (public API only),
/// so each component's step can be counted alone on its closed-loop inputs.
class ComponentLoop {
 public:
  enum Component { kPlant, kNoise, kEkf, kController, kCount };

  explicit ComponentLoop(const ClosedLoopConfig& cfg)
      : cfg_(cfg),
        trim_(ClosedLoop(cfg).trim()),
        plant_(cfg.plant, fcs::trimPlantState(trim_, cfg.plant.actuator), trim_.thrust_N),
        noise_(cfg.noise),
        ekf_(cfg.ekf, cfg.plant.airframe),
        controller_(cfg.controller, cfg.plant.airframe) {}

  /// One sample; counts into tallies[component] when `tallies` is given.
  const ClosedLoopSample& step(Tally* tallies) {
    s_.truth = plant_.truth();
    const std::int64_t k = s_.truth.step;
    const double t = s_.truth.t_s;
    const fcs::SensorSample clean = fcs::measureClean(s_.truth);
    {
      const AllocationCounter c;
      s_.measured = noise_.step(clean);
      if (tallies != nullptr) tallies[kNoise].add(c, k, t);
    }
    {
      const AllocationCounter c;
      s_.estimate = ekf_.step(s_.measured);
      if (tallies != nullptr) tallies[kEkf].add(c, k, t);
    }
    s_.y_r = fcs::referenceAt(cfg_.scenario, trim_.alpha_rad, t);
    const fcs::DtibsInput in = fcs::controllerInput(s_.measured, s_.estimate, cfg_.feed, s_.y_r);
    {
      const AllocationCounter c;
      s_.control = controller_.step(in);
      if (tallies != nullptr) tallies[kController].add(c, k, t);
    }
    {
      const AllocationCounter c;
      plant_.step(s_.control.delta_cmd);
      if (tallies != nullptr) tallies[kPlant].add(c, k, t);
    }
    return s_;
  }

  std::int64_t totalSteps() const { return ClosedLoop(cfg_).totalSteps(); }

 private:
  ClosedLoopConfig cfg_;
  fcs::TrimResult trim_;
  fcs::Plant plant_;
  fcs::NoiseInjector noise_;
  fcs::Ekf ekf_;
  fcs::DtibsController controller_;
  ClosedLoopSample s_;
};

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

/// Runs the component loop, warm-up uncounted, and returns one component's tally.
Tally componentTally(ControllerFeed feed, ComponentLoop::Component which) {
  const ClosedLoopConfig cfg = paperConfig(feed);
  ComponentLoop loop(cfg);
  const std::int64_t n = loop.totalSteps();
  for (std::int64_t k = 0; k < kWarmUpSteps; ++k) loop.step(nullptr);
  Tally tallies[ComponentLoop::kCount];
  for (std::int64_t k = kWarmUpSteps; k < n; ++k) loop.step(tallies);
  expectWindowSpansNoiseSwitchOn(tallies[which], cfg);
  return tallies[which];
}

TEST_P(ZeroAllocation, PlantStepAllocatesNothingAfterWarmUp) {
  const Tally t = componentTally(GetParam(), ComponentLoop::kPlant);
  EXPECT_EQ(t.total(), 0u) << t.describe();
}

TEST_P(ZeroAllocation, NoiseInjectorStepAllocatesNothingAfterWarmUp) {
  const Tally t = componentTally(GetParam(), ComponentLoop::kNoise);
  EXPECT_EQ(t.total(), 0u) << t.describe();
}

TEST_P(ZeroAllocation, EkfStepAllocatesNothingAfterWarmUp) {
  const Tally t = componentTally(GetParam(), ComponentLoop::kEkf);
  EXPECT_EQ(t.total(), 0u) << t.describe();
}

TEST_P(ZeroAllocation, DtibsControllerStepAllocatesNothingAfterWarmUp) {
  const Tally t = componentTally(GetParam(), ComponentLoop::kController);
  EXPECT_EQ(t.total(), 0u) << t.describe();
}

/// The component tests are only meaningful on the closed-loop inputs: the
/// spelled-out loop must reproduce ClosedLoop bit for bit.
TEST_P(ZeroAllocation, ComponentLoopReproducesClosedLoop) {
  const ClosedLoopConfig cfg = paperConfig(GetParam());
  ClosedLoop reference(cfg);
  ComponentLoop components(cfg);
  while (!reference.done()) {
    const ClosedLoopSample& a = reference.step();
    const ClosedLoopSample& b = components.step(nullptr);
    ASSERT_EQ(a.truth.step, b.truth.step);
    ASSERT_TRUE(a.truth.x == b.truth.x) << "step " << a.truth.step;
    ASSERT_TRUE(a.measured.y == b.measured.y) << "step " << a.truth.step;
    ASSERT_TRUE(a.estimate.x_hat == b.estimate.x_hat) << "step " << a.truth.step;
    ASSERT_TRUE(a.control.delta_cmd == b.control.delta_cmd) << "step " << a.truth.step;
  }
}

std::string feedName(const ::testing::TestParamInfo<ControllerFeed>& param) {
  return param.param == ControllerFeed::kEkf ? "EkfIn" : "EkfOut";
}

INSTANTIATE_TEST_SUITE_P(PaperScenario, ZeroAllocation,
                         ::testing::Values(ControllerFeed::kEkf, ControllerFeed::kRaw), feedName);

}  // namespace
