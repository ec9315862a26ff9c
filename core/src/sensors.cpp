#include "fcs/core/sensors.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace fcs {

SensorSample measureClean(const PlantTruth& truth) {
  SensorSample s;
  s.step = truth.step;
  s.t_s = truth.t_s;
  s.y[ch::kAlpha] = truth.alpha_rad;
  s.y[ch::kBeta] = truth.beta_rad;
  s.y.segment<3>(ch::kP) = truth.x.segment<3>(rb::kP);
  s.y.segment<3>(ch::kPhi) = truth.x.segment<3>(rb::kPhi);
  s.y[ch::kV] = truth.V_mps;
  s.y[ch::kH] = -truth.x[rb::kPd];
  s.y.segment<3>(ch::kServoA) = truth.servo_rad;
  s.thrust_N = truth.thrust_N;
  return s;
}

NoiseInjector::NoiseInjector(const NoiseConfig& config)
    : config_(config), rng_(config.seed), faults_(config.seed) {
  if (config.delay_samples < 0 || config.delay_samples > kMaxDelay)
    throw std::invalid_argument("NoiseInjector: delay_samples out of range [0, 64]");
  for (int s = 0; s < FaultTable::kSlots; ++s) {
    const auto i = static_cast<std::size_t>(s);
    if (!config.faults.used[i]) continue;
    if (const char* why = faultProblem(config.faults.fault[i], ch::kCount, maxFaultDelay()))
      throw std::invalid_argument("NoiseInjector: fault " + std::to_string(s) + ": " + why);
    faults_.set(s, &config.faults.fault[i]);
  }
}

SensorSample NoiseInjector::step(const SensorSample& clean) {
  const int n = static_cast<int>(line_.size());
  line_[static_cast<std::size_t>(count_ % n)] = clean;
  // Before the line has filled, the oldest sample available stands in.
  const std::int64_t src = count_ >= config_.delay_samples ? count_ - config_.delay_samples : 0;
  SensorSample out = line_[static_cast<std::size_t>(src % n)];
  out.step = clean.step;  // the period it is delivered in (the consumer's step); t_s says when it was taken
  ++count_;

  const bool on = clean.t_s >= config_.switch_on_s;
  for (int i = 0; i < ch::kCount; ++i) {
    const double w = rng_.normal();
    if (on) out.y[i] += config_.bias[i] + config_.sigma[i] * w;
  }
  // A delay fault adds at most maxFaultDelay() samples, so the line still holds the sample.
  faults_.apply(clean.t_s, out.y, [&](int extra, int c) {
    return line_[static_cast<std::size_t>(std::max<std::int64_t>(0, src - extra) % n)].y[c];
  });
  return out;
}

}  // namespace fcs
