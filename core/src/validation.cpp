#include "fcs/core/validation.hpp"

#include <cmath>

namespace fcs {

namespace {

/// First field of values[0..n) that is not finite (-1: none).
template <class Get>
int firstNotFinite(int n, Get get) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(get(i))) return i;
  return -1;
}

bool within(double v, double max_abs) { return std::abs(v) <= max_abs; }
bool within(double v, double lo, double hi) { return v >= lo && v <= hi; }

}  // namespace

const char* describe(Rejection why) {
  switch (why) {
    case Rejection::kNone: return "accepted";
    case Rejection::kNotFinite: return "not finite (NaN or Inf)";
    case Rejection::kOutOfRange: return "out of range";
    case Rejection::kDuplicate: return "duplicate sequence number";
    case Rejection::kSeqRegress: return "sequence number went back";
    case Rejection::kFromFuture: return "stamped in the future";
    case Rejection::kTooOld: return "stamped too long ago";
    case Rejection::kOutlier: return "outlier (NIS above the gate)";
    case Rejection::kStepPassed: return "came after its step was computed";
  }
  return "unknown";
}

Verdict StreamCheck::check(const SampleHeader& h, std::int64_t now_ns, bool check_age,
                           const ValidationConfig& config) {
  restart_pending_ = false;
  const double ahead_s = (static_cast<double>(h.stamp_ns) - static_cast<double>(now_ns)) * 1e-9;
  if (ahead_s > config.max_future_s) return {Rejection::kFromFuture, -1};
  if (check_age && -ahead_s > config.max_age_s) return {Rejection::kTooOld, -1};
  if (any_ && h.seq <= last_.seq) {
    // A writer that restarted counts from the beginning again but stamps later
    // than anything seen; a replayed or redelivered sample stamps no later.
    if (h.stamp_ns <= last_.stamp_ns) return {h.seq == last_.seq ? Rejection::kDuplicate : Rejection::kSeqRegress, -1};
    restart_pending_ = true;
  }
  return {};
}

void StreamCheck::accept(const SampleHeader& h) {
  if (restart_pending_) ++resyncs_;
  restart_pending_ = false;
  any_ = true;
  last_ = h;
}

Verdict checkSensor(const SensorSample& s, const ValidationConfig& c) {
  const int bad = firstNotFinite(ch::kCount + 2, [&](int i) {
    return i < ch::kCount ? s.y[i] : i == ch::kCount ? s.thrust_N : s.t_s;
  });
  if (bad >= 0) return {Rejection::kNotFinite, bad};
  const auto& y = s.y;
  for (int i : {ch::kAlpha, ch::kBeta})
    if (!within(y[i], c.alpha_beta_max_rad)) return {Rejection::kOutOfRange, i};
  for (int i : {ch::kP, ch::kQ, ch::kR})
    if (!within(y[i], c.rate_max_radps)) return {Rejection::kOutOfRange, i};
  if (!within(y[ch::kPhi], c.phi_max_rad)) return {Rejection::kOutOfRange, ch::kPhi};
  if (!within(y[ch::kTheta], c.theta_max_rad)) return {Rejection::kOutOfRange, ch::kTheta};
  if (!within(y[ch::kV], c.V_min_mps, c.V_max_mps)) return {Rejection::kOutOfRange, ch::kV};
  if (!within(y[ch::kH], c.h_min_m, c.h_max_m)) return {Rejection::kOutOfRange, ch::kH};
  for (int i : {ch::kServoA, ch::kServoE, ch::kServoR})
    if (!within(y[i], c.surface_max_rad)) return {Rejection::kOutOfRange, i};
  if (!within(s.thrust_N, 0.0, c.thrust_max_N)) return {Rejection::kOutOfRange, ch::kCount};
  if (s.t_s < 0) return {Rejection::kOutOfRange, ch::kCount + 1};
  return {};
}

const char* sensorFieldName(int field) {
  static const char* const names[] = {"alpha_rad", "beta_rad", "p_radps",    "q_radps",    "r_radps",
                                      "phi_rad",   "theta_rad", "psi_rad",   "V_mps",      "h_m",
                                      "servo_rad[0]", "servo_rad[1]", "servo_rad[2]", "thrust_N", "t_s"};
  return field >= 0 && field < ch::kCount + 2 ? names[field] : "header";
}

Verdict checkEstimate(const EkfOutput& e, double t_s, const ValidationConfig& c) {
  const int bad = firstNotFinite(17, [&](int i) {
    return i < 5 ? e.x_hat[i] : i < 10 ? e.P_diag[i - 5] : i < 15 ? e.innovation[i - 10] : i == 15 ? e.nis : t_s;
  });
  if (bad >= 0) return {Rejection::kNotFinite, bad};
  for (int i : {xf::kAlpha, xf::kBeta})
    if (!within(e.x_hat[i], c.alpha_beta_max_rad)) return {Rejection::kOutOfRange, i};
  for (int i : {xf::kP, xf::kQ, xf::kR})
    if (!within(e.x_hat[i], c.rate_max_radps)) return {Rejection::kOutOfRange, i};
  for (int i = 0; i < 5; ++i)
    if (e.P_diag[i] < 0) return {Rejection::kOutOfRange, 5 + i};
  if (e.nis < 0) return {Rejection::kOutOfRange, 15};
  if (t_s < 0) return {Rejection::kOutOfRange, 16};
  // The FDI's fields (a message from elsewhere may carry anything): 5 channels, causes 0..kDelay.
  if (e.isolated >> 5) return {Rejection::kOutOfRange, 17};
  for (int i = 0; i < 5; ++i)
    if (static_cast<int>(e.isolation_cause[static_cast<std::size_t>(i)]) > static_cast<int>(FdiTest::kDelay))
      return {Rejection::kOutOfRange, 18 + i};
  return {};
}

const char* estimateFieldName(int field) {
  static const char* const names[] = {
      "x_hat[0] (alpha)", "x_hat[1] (beta)", "x_hat[2] (p)", "x_hat[3] (q)", "x_hat[4] (r)", "P_diag[0]",
      "P_diag[1]",        "P_diag[2]",       "P_diag[3]",    "P_diag[4]",    "innovation[0]", "innovation[1]",
      "innovation[2]",    "innovation[3]",   "innovation[4]", "nis",          "t_s",
      "isolated (bits 0-4: alpha beta p q r)", "isolation_cause[0] (0..4)", "isolation_cause[1] (0..4)",
      "isolation_cause[2] (0..4)", "isolation_cause[3] (0..4)", "isolation_cause[4] (0..4)"};
  return field >= 0 && field < 23 ? names[field] : "header";
}

Verdict checkCommand(const Vec3& d, const ValidationConfig& c) {
  const int bad = firstNotFinite(3, [&](int i) { return d[i]; });
  if (bad >= 0) return {Rejection::kNotFinite, bad};
  for (int i = 0; i < 3; ++i)
    if (!within(d[i], c.surface_max_rad)) return {Rejection::kOutOfRange, i};
  return {};
}

const char* commandFieldName(int field) {
  static const char* const names[] = {"delta_cmd_rad[0] (aileron)", "delta_cmd_rad[1] (elevator)",
                                      "delta_cmd_rad[2] (rudder)"};
  return field >= 0 && field < 3 ? names[field] : "header";
}

Verdict checkReference(const Vec3& y_r, double t_s, const ValidationConfig& c) {
  const int bad = firstNotFinite(4, [&](int i) { return i < 3 ? y_r[i] : t_s; });
  if (bad >= 0) return {Rejection::kNotFinite, bad};
  if (!within(y_r[att::kPhi], c.phi_max_rad)) return {Rejection::kOutOfRange, att::kPhi};
  for (int i : {att::kAlpha, att::kBeta})
    if (!within(y_r[i], c.alpha_beta_max_rad)) return {Rejection::kOutOfRange, i};
  if (t_s < 0) return {Rejection::kOutOfRange, 3};
  return {};
}

const char* referenceFieldName(int field) {
  static const char* const names[] = {"phi_r_rad", "alpha_r_rad", "beta_r_rad", "t_s"};
  return field >= 0 && field < 4 ? names[field] : "header";
}

Verdict checkTime(double t_s) {
  if (!std::isfinite(t_s)) return {Rejection::kNotFinite, 0};
  if (t_s < 0) return {Rejection::kOutOfRange, 0};
  return {};
}

const char* timeFieldName(int field) { return field == 0 ? "t_s" : "header"; }

}  // namespace fcs
