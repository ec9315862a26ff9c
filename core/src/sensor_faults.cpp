#include "fcs/core/sensor_faults.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fcs {

const char* faultKindName(FaultKind kind) {
  switch (kind) {
    case FaultKind::kDropout: return "dropout";
    case FaultKind::kStuck: return "stuck";
    case FaultKind::kSpike: return "spike";
    case FaultKind::kDelay: return "delay";
    case FaultKind::kBias: return "bias";
    case FaultKind::kDrift: return "drift";
    case FaultKind::kNoise: return "noise";
  }
  return "unknown";
}

const char* faultKindNames() { return "dropout, stuck, spike, delay, bias, drift, noise"; }

const char* faultProblem(const SensorFault& f, int channel_count, int max_delay_samples) {
  if (static_cast<int>(f.kind) > static_cast<int>(FaultKind::kNoise))
    return "kind: allowed dropout, stuck, spike, delay, bias, drift, noise";
  if (f.channels == 0) return "channels: at least one channel";
  if (channel_count < 32 && (f.channels >> channel_count) != 0) return "channels: a channel index beyond the sample";
  if (!std::isfinite(f.start_s) || std::isnan(f.end_s) || !(f.end_s > f.start_s))
    return "start_s/end_s: a finite start before the end (end may be .inf)";
  if (!(f.probability >= 0.0 && f.probability <= 1.0)) return "probability: a number in [0, 1]";
  if (f.kind == FaultKind::kDropout && f.burst_samples < 1) return "burst_samples: an integer >= 1";
  if (!std::isfinite(f.magnitude)) return "magnitude: a finite number";
  if (f.kind == FaultKind::kNoise && f.magnitude < 0.0) return "magnitude: the added noise std, a number >= 0";
  if (f.kind == FaultKind::kDelay && (f.delay_samples < 1 || f.delay_samples > max_delay_samples))
    return "delay_samples: an integer from 1 to the delay line's room (64 minus noise delay_samples)";
  return nullptr;
}

int FaultTable::count() const {
  int n = 0;
  for (bool u : used) n += u ? 1 : 0;
  return n;
}

void SensorFaults::set(int slot, const SensorFault* fault) {
  if (slot < 0 || slot >= FaultTable::kSlots)
    throw std::invalid_argument("fault slot " + std::to_string(slot) + " out of range [0, " +
                                std::to_string(FaultTable::kSlots - 1) + "]");
  const auto idx = static_cast<std::size_t>(slot);
  if (fault && faultProblem(*fault, 32, 1 << 30))
    throw std::invalid_argument(std::string("fault slot ") + std::to_string(slot) + ": " +
                                faultProblem(*fault, 32, 1 << 30));
  table_.used[idx] = fault != nullptr;
  if (fault) table_.fault[idx] = *fault;
  burst_left_[idx] = 0;
  stuck_held_[idx] = false;
}

void SensorFaults::clearAll() {
  for (int s = 0; s < FaultTable::kSlots; ++s) set(s, nullptr);
}

}  // namespace fcs
