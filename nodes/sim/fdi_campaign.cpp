#include "fdi_campaign.hpp"

#include <algorithm>
#include <cmath>

namespace fcs::sim {
namespace {

constexpr double kFaultLength_s = 10.0;
constexpr double kAfter_s = 2.0;  ///< the attitude error is watched this long after the fault ends

double between(Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }

Vec3 attitude(const ClosedLoopSample& s) { return Vec3(s.truth.x[rb::kPhi], s.truth.alpha_rad, s.truth.beta_rad); }

}  // namespace

FdiFreeRun flyFaultFree(const ClosedLoopConfig& base, const CampaignConfig& campaign, std::uint64_t seed,
                        std::uint64_t index) {
  const ClosedLoopConfig cfg = applyDraw(base, drawRun(campaign, seed, index));
  ClosedLoop loop(cfg);
  FdiFreeRun r;
  r.index = index;
  while (!loop.done()) {
    const ClosedLoopSample& s = loop.step();
    if (s.estimate.isolated && r.first_channel < 0) {
      for (int i = 0; i < 5 && r.first_channel < 0; ++i)
        if (s.estimate.isolated >> i & 1u) r.first_channel = i;
      r.first_cause = s.estimate.isolation_cause[static_cast<std::size_t>(r.first_channel)];
      r.first_t_s = s.truth.t_s;
    }
  }
  const FdiOutput& f = loop.fdi().output();
  r.isolations = f.isolations;
  for (const Vec3& p : f.peak_ratio) r.peak_ratio = r.peak_ratio.cwiseMax(p);
  return r;
}

SensorFault drawFault(FaultKind kind, const Vec5& sigma, std::uint64_t seed, std::uint64_t index) {
  // A stream apart from drawRun's (its seed mixes in the kind), so the plant draw stays the fault-free campaign's.
  Rng rng((seed * 0x9E3779B97F4A7C15ULL + index + 1) ^ (0xfd1'0000'0000ULL + static_cast<std::uint64_t>(kind)));
  SensorFault f;
  f.kind = kind;
  const int channel = std::min(4, static_cast<int>(rng.uniform() * 5.0));
  f.channels = 1u << channel;
  f.start_s = between(rng, 15.0, 45.0);
  f.end_s = f.start_s + kFaultLength_s;
  const double sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
  const double s = sigma[channel];
  switch (kind) {
    case FaultKind::kBias: f.magnitude = sign * s * between(rng, 1.0, 2.0); break;
    case FaultKind::kDrift: f.magnitude = sign * s * between(rng, 0.25, 1.0); break;
    case FaultKind::kNoise: f.magnitude = s * between(rng, 1.0, 2.0); break;
    case FaultKind::kDelay: f.delay_samples = 4 + std::min(12, static_cast<int>(rng.uniform() * 13.0)); break;
    default: break;
  }
  return f;
}

FdiFaultRun flyFault(const ClosedLoopConfig& base, const CampaignConfig& campaign, FaultKind kind,
                     std::uint64_t seed, std::uint64_t index) {
  ClosedLoopConfig cfg = applyDraw(base, drawRun(campaign, seed, index));
  FdiFaultRun r;
  r.index = index;
  r.fault = drawFault(kind, cfg.ekf.sigma_meas, seed, index);
  for (int i = 0; i < 5; ++i)
    if (r.fault.channels >> i & 1u) r.channel = i;
  const double end_s = std::min(cfg.scenario.duration_s, r.fault.end_s + kAfter_s);
  cfg.scenario.duration_s = end_s;
  ClosedLoopConfig faulty = cfg;
  faulty.noise.faults.fault[0] = r.fault;
  faulty.noise.faults.used[0] = true;
  ClosedLoopConfig off = faulty;
  off.failsafe.fdi.enabled = false;
  ClosedLoop clean(cfg), with(faulty), without(off);
  while (!with.done()) {
    const ClosedLoopSample& c = clean.step();
    const ClosedLoopSample& a = with.step();
    const ClosedLoopSample& b = without.step();
    const double t = c.truth.t_s;
    if (a.estimate.isolated && r.named_channel < 0) {
      if (t < r.fault.start_s) r.false_alarm = true;
      for (int i = 0; i < 5 && r.named_channel < 0; ++i)
        if (a.estimate.isolated >> i & 1u) r.named_channel = i;
      r.cause = a.estimate.isolation_cause[static_cast<std::size_t>(r.named_channel)];
      r.detect_s = t - r.fault.start_s;
    }
    if (t >= r.fault.start_s) {
      r.worst_err_fdi_deg = std::max(r.worst_err_fdi_deg, rad2deg((attitude(a) - attitude(c)).cwiseAbs().maxCoeff()));
      r.worst_err_off_deg = std::max(r.worst_err_off_deg, rad2deg((attitude(b) - attitude(c)).cwiseAbs().maxCoeff()));
    }
  }
  return r;
}

}  // namespace fcs::sim
