#pragma once
// Fault detection and isolation over Monte Carlo campaigns (issue 15 part 3,
// docs/fault-tolerance.md): fault-free runs for the false-alarm count and the
// margins of the thresholds, and fault runs (random channel, start, size) for
// the detection time, the channel named and the attitude error with and
// without the FDI. Pure functions of (base config, ranges, seed, index).
#include <cstdint>

#include "campaign.hpp"

namespace fcs::sim {

/// A fault-free run: what the FDI isolated, and how close each test came.
struct FdiFreeRun {
  std::uint64_t index = 0;
  std::uint64_t isolations = 0;
  int first_channel = -1;     ///< the first channel isolated (-1: none)
  FdiTest first_cause = FdiTest::kNone;
  double first_t_s = -1.0;
  Vec3 peak_ratio = Vec3::Zero();  ///< largest statistic / threshold over the run and the channels: cusum, chi2, delay
};

FdiFreeRun flyFaultFree(const ClosedLoopConfig& base, const CampaignConfig& campaign, std::uint64_t seed,
                        std::uint64_t index);

/// The fault run `index` of a campaign of `kind`: a channel of alpha beta p q r, a start in
/// [15, 45] s (noise is on from 12 s), 10 s long, and a size in sigmas of the channel's noise:
/// bias +-[1, 2], drift +-[0.25, 1] per s, noise std [1, 2], delay [4, 16] samples.
SensorFault drawFault(FaultKind kind, const Vec5& sigma_meas, std::uint64_t seed, std::uint64_t index);

struct FdiFaultRun {
  std::uint64_t index = 0;
  SensorFault fault;
  int channel = 0;             ///< the faulty channel (x_F index)
  double detect_s = -1.0;      ///< first isolation after the start, from the start (-1: none)
  int named_channel = -1;      ///< the channel that first isolation named
  FdiTest cause = FdiTest::kNone;
  bool false_alarm = false;    ///< an isolation before the fault started
  /// Largest |attitude (phi alpha beta) - the same draw's fault-free flight| over [start, end + 2 s], deg.
  double worst_err_fdi_deg = 0.0, worst_err_off_deg = 0.0;
};

FdiFaultRun flyFault(const ClosedLoopConfig& base, const CampaignConfig& campaign, FaultKind kind,
                     std::uint64_t seed, std::uint64_t index);

}  // namespace fcs::sim
