#pragma once
// Checks every sample a node consumes before it reaches a core component
// (DESIGN "Reliability"): finite, within physical ranges, in sequence, and
// stamped neither in the future nor too long ago. Pure functions of the
// sample, the limits and the receiver's clock reading; no clocks, no I/O.
#include <cstdint>

#include "fcs/core/ekf.hpp"
#include "fcs/core/sensors.hpp"

namespace fcs {

/// Physical ranges and stamp limits of accepted samples (config/failsafe.yaml "validation").
struct ValidationConfig {
  double alpha_beta_max_rad = deg2rad(30);  ///< |alpha|, |beta| of measurements, estimates and references
  double rate_max_radps = 10.0;             ///< |p|, |q|, |r|
  double phi_max_rad = kPi;                 ///< |phi| (measurement) and |phi_r| (reference)
  double theta_max_rad = kPi / 2;           ///< |theta| (psi, the unwrapped heading, only needs to be finite)
  double V_min_mps = 0.0, V_max_mps = 100.0;   ///< airspeed
  double h_min_m = -1000.0, h_max_m = 20000.0;  ///< altitude
  double surface_max_rad = deg2rad(25);     ///< |servo position|, |surface command|: the servo limit
  double thrust_max_N = 1000.0;             ///< 0 <= thrust <= this
  double max_future_s = 0.05;               ///< a publish stamp this far ahead of the receiver's clock is rejected
  double max_age_s = 0.5;                   ///< realtime: a sample published this long ago is rejected
};

/// Why a sample was rejected (kNone: accepted).
enum class Rejection : std::uint8_t {
  kNone = 0,
  kNotFinite,    ///< NaN or Inf in a field
  kOutOfRange,   ///< a field outside its ValidationConfig range
  kDuplicate,    ///< same sequence number as the last accepted sample
  kSeqRegress,   ///< older sequence number than the last accepted one, and not a restarted writer
  kFromFuture,   ///< publish stamp ahead of the receiver's clock
  kTooOld,       ///< publish stamp older than max_age_s
  kOutlier,      ///< the EKF's NIS gate: inconsistent with the estimate (ekf.hpp)
  kStepPassed,   ///< its step was computed without it, and past (realtime: it came late; step_order.hpp)
};
const char* describe(Rejection why);

/// A verdict: why (kNone: accepted) and the offending field of the checked
/// type (-1: the header or none), named by the type's fieldName function.
struct Verdict {
  Rejection why = Rejection::kNone;
  int field = -1;
  bool ok() const { return why == Rejection::kNone; }
};

/// The header fields a stream check reads (idl/header.idl).
struct SampleHeader {
  std::uint64_t stamp_ns = 0;  ///< CLOCK_REALTIME at publication
  std::uint64_t seq = 0;       ///< per-writer sequence, +1 per sample
};

/// Sequence and stamp checks of one stream (one per reader). A sequence
/// number below the last accepted one is a replay, unless its publish stamp
/// is newer than the last accepted sample's: then the writer restarted (it
/// counts from 0 again) and the stream resynchronises on it.
class StreamCheck {
 public:
  /// now_ns: the receiver's CLOCK_REALTIME; check_age: realtime (a lockstep
  /// sample may wait for a slow peer, and a late joiner gets old ones on purpose).
  Verdict check(const SampleHeader& h, std::int64_t now_ns, bool check_age, const ValidationConfig& config);
  /// Call when the sample passed every check: it becomes the last accepted one.
  void accept(const SampleHeader& h);
  /// Writer restarts seen so far.
  std::uint64_t resyncs() const { return resyncs_; }

 private:
  bool any_ = false;
  bool restart_pending_ = false;
  SampleHeader last_{};
  std::uint64_t resyncs_ = 0;
};

/// Channels of a SensorSample (ch::Index), then ch::kCount for thrust_N and
/// ch::kCount + 1 for t_s.
Verdict checkSensor(const SensorSample& s, const ValidationConfig& config);
const char* sensorFieldName(int field);

/// x_hat [alpha beta p q r] (0..4), P_diag (5..9, finite and >= 0), innovation (10..14), nis (15), t_s (16).
Verdict checkEstimate(const EkfOutput& e, double t_s, const ValidationConfig& config);
const char* estimateFieldName(int field);

/// Surface commands [a e r] (0..2), within +-surface_max_rad.
Verdict checkCommand(const Vec3& delta_cmd_rad, const ValidationConfig& config);
const char* commandFieldName(int field);

/// Attitude reference [phi alpha beta] (0..2), t_s (3).
Verdict checkReference(const Vec3& y_r, double t_s, const ValidationConfig& config);
const char* referenceFieldName(int field);

/// Simulated time of a clock tick (0), finite and >= 0.
Verdict checkTime(double t_s);
const char* timeFieldName(int field);

}  // namespace fcs
