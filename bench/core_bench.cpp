// Microbenchmarks of fcs::core: one closed-loop step, each component's step
// alone, and the whole 60 s paper scenario (EKF in, then EKF out).
//
// The component benchmarks replay realistic inputs: a ClosedLoop runs the
// paper scenario to t = 13 s (noise on), a copy of each component is taken,
// and the inputs each one receives over the next kWindowSteps samples are
// recorded from the loop. Each benchmark steps its copy through that
// recording and is restored from the 13 s copy, outside the timed region,
// when the recording runs out.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "fcs/core/closed_loop.hpp"

namespace {

using namespace fcs;

constexpr double kSnapshotTime_s = 13.0;     // noise is on (switch-on at 12 s)
constexpr std::int64_t kWindowSteps = 2800;  // 13 s .. 27 s

/// Components at t = 13 s of the paper scenario (EKF in), plus the inputs each
/// of them receives over the following kWindowSteps samples.
struct Recording {
  Plant plant;
  NoiseInjector noise;
  Ekf ekf;
  DtibsController controller;
  std::vector<Vec3> delta_cmd;          // plant input
  std::vector<SensorSample> clean;      // noise-injector input
  std::vector<SensorSample> measured;   // EKF input
  std::vector<DtibsInput> ctrl_in;      // controller input

  explicit Recording(const ClosedLoop& loop)
      : plant(loop.plant()), noise(loop.noise()), ekf(loop.ekf()), controller(loop.controller()) {}
};

ClosedLoop loopAtSnapshot(const ClosedLoopConfig& cfg) {
  ClosedLoop loop(cfg);
  const auto k_snap = static_cast<std::int64_t>(kSnapshotTime_s / cfg.plant.Ts_s + 0.5);
  while (loop.steps() < k_snap) loop.step();
  return loop;
}

const Recording& recording() {
  static const Recording rec = [] {
    ClosedLoop loop = loopAtSnapshot(ClosedLoopConfig{});  // the paper scenario, EKF in
    Recording r(loop);
    for (std::int64_t k = 0; k < kWindowSteps; ++k) {
      const ClosedLoopSample& s = loop.step();
      r.clean.push_back(s.clean);
      r.measured.push_back(s.measured);
      r.ctrl_in.push_back(s.controller_input);
      r.delta_cmd.push_back(s.control.delta_cmd);
    }
    return r;
  }();
  return rec;
}

/// Steps a copy of one snapshot component through its recorded inputs.
template <class Component, class Input>
void replay(benchmark::State& state, const Component& snapshot, const std::vector<Input>& inputs) {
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
