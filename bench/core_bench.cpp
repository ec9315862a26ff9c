// Microbenchmarks of fcs::core: one closed-loop step, each component's step
// alone, and the whole 60 s paper scenario (EKF in, then EKF out).
//
// The component benchmarks replay realistic inputs: a mirror of the
// ClosedLoop::step() wiring (public API only) is run to t = 13 s, which gives
// every component in its state at that sample, and the inputs each one sees
// over the next kWindowSteps samples are recorded. Each benchmark steps its
// component through that recording; at its end the component is restored from
// the 13 s snapshot outside the timed region, so the replayed trajectory is
// exactly the closed-loop one (checked bit for bit against ClosedLoop).
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "fcs/core/closed_loop.hpp"

namespace {

using namespace fcs;

constexpr double kSnapshotTime_s = 13.0;        // noise is on (switch-on at 12 s)
constexpr std::int64_t kWindowSteps = 2800;     // 13 s .. 27 s

/// Components at t = 13 s of the paper scenario (EKF in), plus the inputs each
/// of them receives over the following kWindowSteps samples.
struct Recording {
  ClosedLoopConfig config;
  TrimResult trim;
  Plant plant;
  NoiseInjector noise;
  Ekf ekf;
  DtibsController controller;

  std::vector<Vec3> delta_cmd;          // plant input
  std::vector<SensorSample> clean;      // noise-injector input
  std::vector<SensorSample> measured;   // EKF input
  std::vector<DtibsInput> ctrl_in;      // controller input
  ClosedLoopSample sample_13s;          // from the reference ClosedLoop
  bool matches_closed_loop = false;

  explicit Recording(const ClosedLoopConfig& cfg, const TrimResult& t)
      : config(cfg),
        trim(t),
        plant(cfg.plant, trimPlantState(t, cfg.plant.actuator), t.thrust_N),
        noise(cfg.noise),
        ekf(cfg.ekf, cfg.plant.airframe),
        controller(cfg.controller, cfg.plant.airframe) {}

  std::size_t size() const { return delta_cmd.size(); }
};

/// The body of ClosedLoop::step() on separate components; records the inputs
/// when `rec` is given.
ClosedLoopSample mirrorStep(const ClosedLoopConfig& cfg, const TrimResult& trim, Plant& plant, NoiseInjector& noise,
                            Ekf& ekf, DtibsController& controller, Recording* rec) {
  ClosedLoopSample s;
  s.truth = plant.truth();
  const SensorSample clean = measureClean(s.truth);
  s.measured = noise.step(clean);
  s.estimate = ekf.step(s.measured);
  s.y_r = referenceAt(cfg.scenario, trim.alpha_rad, s.truth.t_s);
  const DtibsInput in = controllerInput(s.measured, s.estimate, cfg.feed, s.y_r);
  s.control = controller.step(in);
  plant.step(s.control.delta_cmd);
  if (rec != nullptr) {
    rec->clean.push_back(clean);
    rec->measured.push_back(s.measured);
    rec->ctrl_in.push_back(in);
    rec->delta_cmd.push_back(s.control.delta_cmd);
  }
  return s;
}

bool sameSample(const ClosedLoopSample& a, const ClosedLoopSample& b) {
  return a.truth.step == b.truth.step && a.truth.x == b.truth.x && a.truth.servo_rad == b.truth.servo_rad &&
         a.measured.y == b.measured.y && a.estimate.x_hat == b.estimate.x_hat &&
         a.estimate.P_diag == b.estimate.P_diag && a.y_r == b.y_r && a.control.delta_cmd == b.control.delta_cmd;
}

const Recording& recording() {
  static const Recording rec = [] {
    const ClosedLoopConfig cfg;  // the paper scenario, EKF in
    ClosedLoop reference(cfg);
    Recording r(cfg, reference.trim());
    const auto k_snap = static_cast<std::int64_t>(kSnapshotTime_s / cfg.plant.Ts_s + 0.5);
    for (std::int64_t k = 0; k < k_snap; ++k) {
      reference.step();
      mirrorStep(r.config, r.trim, r.plant, r.noise, r.ekf, r.controller, nullptr);
    }
    r.sample_13s = reference.step();  // the sample at t = 13 s

    // Record the window on copies; the members stay at the 13 s snapshot.
    Plant plant = r.plant;
    NoiseInjector noise = r.noise;
    Ekf ekf = r.ekf;
    DtibsController controller = r.controller;
    r.delta_cmd.reserve(kWindowSteps);
    r.clean.reserve(kWindowSteps);
    r.measured.reserve(kWindowSteps);
    r.ctrl_in.reserve(kWindowSteps);
    const ClosedLoopSample first = mirrorStep(r.config, r.trim, plant, noise, ekf, controller, &r);
    bool same = sameSample(first, r.sample_13s);
    for (std::int64_t k = 1; k < kWindowSteps; ++k) {
      const ClosedLoopSample s = mirrorStep(r.config, r.trim, plant, noise, ekf, controller, &r);
      same = same && sameSample(s, reference.step());
    }
    r.matches_closed_loop = same;
    return r;
  }();
  return rec;
}

/// Steps a copy of one snapshot component through its recorded inputs.
template <class Component, class Input>
void replay(benchmark::State& state, const Component& snapshot, const std::vector<Input>& inputs) {
  if (!recording().matches_closed_loop) {
    state.SkipWithError("component mirror does not reproduce ClosedLoop; inputs would not be realistic");
    return;
  }
  Component c = snapshot;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.step(inputs[i]));
    if (++i == inputs.size()) {
      state.PauseTiming();
      c = snapshot;
      i = 0;
      state.ResumeTiming();
    }
  }
}

void BM_ClosedLoopStep(benchmark::State& state) {
  const ClosedLoopConfig cfg;
  std::optional<ClosedLoop> loop;
  loop.emplace(cfg);
  for (auto _ : state) {
    benchmark::DoNotOptimize(loop->step());
    if (loop->done()) {
      state.PauseTiming();
      loop.emplace(cfg);
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_ClosedLoopStep);

void BM_PlantStep(benchmark::State& state) { replay(state, recording().plant, recording().delta_cmd); }
BENCHMARK(BM_PlantStep);

void BM_NoiseStep(benchmark::State& state) { replay(state, recording().noise, recording().clean); }
BENCHMARK(BM_NoiseStep);

void BM_EkfStep(benchmark::State& state) { replay(state, recording().ekf, recording().measured); }
BENCHMARK(BM_EkfStep);

void BM_ControllerStep(benchmark::State& state) { replay(state, recording().controller, recording().ctrl_in); }
BENCHMARK(BM_ControllerStep);

/// The whole paper scenario twice, EKF in then EKF out, construction (trim) included.
void BM_PaperScenarioBothRuns(benchmark::State& state) {
  for (auto _ : state) {
    for (const ControllerFeed feed : {ControllerFeed::kEkf, ControllerFeed::kRaw}) {
      ClosedLoopConfig cfg;
      cfg.feed = feed;
      ClosedLoop loop(cfg);
      while (!loop.done()) benchmark::DoNotOptimize(loop.step());
      benchmark::DoNotOptimize(loop.steps());
    }
  }
}
BENCHMARK(BM_PaperScenarioBothRuns)->Unit(benchmark::kMillisecond);

}  // namespace
