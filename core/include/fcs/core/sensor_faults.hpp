#pragma once
// Sensor fault modes of the noise injector (issue "fault tolerance" item 3):
// dropouts (probability and bursts), stuck sensor, spikes, extra delay, a
// bias step, a drift (ramp) and a noise increase (issue 15), each on a set of
// channels over [start_s, end_s) of sample time.
// A dropped channel reads NaN: the sample is "not there" for every consumer,
// which rejects it (validation.hpp) and falls back, in lockstep too, where a
// sample that never came could not be told from a slow one.
#include <array>
#include <cstdint>
#include <limits>

#include "fcs/core/random.hpp"
#include "fcs/core/types.hpp"

namespace fcs {

enum class FaultKind : std::uint8_t { kDropout = 0, kStuck, kSpike, kDelay, kBias, kDrift, kNoise };
const char* faultKindName(FaultKind kind);
/// Names of the kinds, for messages: "dropout, stuck, spike, delay, bias, drift, noise".
const char* faultKindNames();

struct SensorFault {
  FaultKind kind = FaultKind::kDropout;
  std::uint32_t channels = 0;  ///< bit i: channel ch::Index i
  double start_s = 0.0;        ///< active over [start_s, end_s) of sample time t_s
  double end_s = std::numeric_limits<double>::infinity();
  double probability = 1.0;    ///< dropout: chance a burst starts at a sample; spike: chance per sample
  int burst_samples = 1;       ///< dropout: samples lost per burst (>= 1)
  /// SI by channel (rad, rad/s, m/s, m): spike: amplitude (random sign); bias: step added;
  /// drift: rate of the ramp added, per second from start_s; noise: std of the white noise added.
  double magnitude = 0.0;
  int delay_samples = 0;       ///< delay: samples of delay added to the channel

  bool activeAt(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

/// What is wrong with a fault, naming the field and what is allowed (null: nothing).
/// max_delay_samples: the extra delay the injector's line still holds.
const char* faultProblem(const SensorFault& f, int channel_count, int max_delay_samples);

/// The fault table: a fixed number of slots (no allocation), each empty or holding one fault.
struct FaultTable {
  static constexpr int kSlots = 8;
  std::array<SensorFault, kSlots> fault{};
  std::array<bool, kSlots> used{};
  int count() const;
};

/// Applies the table to each delivered measurement. Random draws come from a
/// stream of their own, so faults never change the noise sequence.
class SensorFaults {
 public:
  explicit SensorFaults(std::uint64_t seed) : rng_(seed ^ 0x5eed'fa17'0000'0001ULL) {}

  /// Replaces slot `slot` (0..kSlots-1) or, with `fault` null, clears it.
  /// The fault must have passed faultProblem (std::invalid_argument otherwise).
  void set(int slot, const SensorFault* fault);
  void clearAll();
  const FaultTable& table() const { return table_; }

  /// y: the measurement delivered at time t_s; older(n, c): channel c of the
  /// measurement n samples older (the injector's delay line, noise-free).
  template <class Older>
  void apply(double t_s, Eigen::Ref<Eigen::VectorXd> y, Older older);

 private:
  FaultTable table_;
  std::array<int, FaultTable::kSlots> burst_left_{};
  std::array<bool, FaultTable::kSlots> stuck_held_{};
  std::array<std::array<double, 32>, FaultTable::kSlots> stuck_value_{};
  Rng rng_;
};

template <class Older>
void SensorFaults::apply(double t_s, Eigen::Ref<Eigen::VectorXd> y, Older older) {
  const int n = static_cast<int>(y.size());
  for (int s = 0; s < FaultTable::kSlots; ++s) {
    if (!table_.used[static_cast<std::size_t>(s)]) continue;
    const SensorFault& f = table_.fault[static_cast<std::size_t>(s)];
    const auto idx = static_cast<std::size_t>(s);
    if (!f.activeAt(t_s)) {
      stuck_held_[idx] = false;  // a stuck fault that ends lets go; a later window sticks anew
      burst_left_[idx] = 0;
      continue;
    }
    switch (f.kind) {
      case FaultKind::kDropout:
        if (burst_left_[idx] == 0 && rng_.uniform() < f.probability) burst_left_[idx] = f.burst_samples;
        break;
      case FaultKind::kStuck:
        if (!stuck_held_[idx])
          for (int c = 0; c < n; ++c) stuck_value_[idx][static_cast<std::size_t>(c)] = y[c];
        stuck_held_[idx] = true;
        break;
      default: break;
    }
    const double since_start_s = t_s - f.start_s;
    const double spike_sign = f.kind == FaultKind::kSpike && rng_.uniform() < f.probability
                                  ? (rng_.uniform() < 0.5 ? -1.0 : 1.0)
                                  : 0.0;
    for (int c = 0; c < n; ++c) {
      if (!(f.channels >> c & 1u)) continue;
      switch (f.kind) {
        case FaultKind::kDropout:
          if (burst_left_[idx] > 0) y[c] = std::numeric_limits<double>::quiet_NaN();
          break;
        case FaultKind::kStuck: y[c] = stuck_value_[idx][static_cast<std::size_t>(c)]; break;
        case FaultKind::kSpike: y[c] += spike_sign * f.magnitude; break;
        // The channel's clean reading from delay_samples earlier; its noise and bias stay (a late sensor is still noisy).
        case FaultKind::kDelay: y[c] += older(f.delay_samples, c) - older(0, c); break;
        case FaultKind::kBias: y[c] += f.magnitude; break;
        case FaultKind::kDrift: y[c] += f.magnitude * since_start_s; break;
        case FaultKind::kNoise: y[c] += f.magnitude * rng_.normal(); break;
      }
    }
    if (f.kind == FaultKind::kDropout && burst_left_[idx] > 0) --burst_left_[idx];
  }
}

}  // namespace fcs
