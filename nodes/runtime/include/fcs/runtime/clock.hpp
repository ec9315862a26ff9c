#pragma once
// The node runtime's clocks, in ns: CLOCK_REALTIME for header stamps,
// CLOCK_MONOTONIC for deadlines, ages and latencies.
#include <time.h>

#include <cstdint>

namespace fcs::runtime {

inline std::int64_t clockNs(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
inline std::int64_t realtimeNs() { return clockNs(CLOCK_REALTIME); }
inline std::int64_t monotonicNs() { return clockNs(CLOCK_MONOTONIC); }

}  // namespace fcs::runtime
