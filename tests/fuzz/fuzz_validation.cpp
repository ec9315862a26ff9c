// libFuzzer target of the sample validator (core/validation.hpp). The bytes
// become a ValidationConfig (the defaults or fuzzed), then a series of checks:
// sensor samples, EKF outputs, surface commands, references, clock ticks, each
// with a header through one StreamCheck. Every verdict is re-derived here
// independently: accepted exactly when every field is finite and within the
// configured range; a rejection names a field that is bad for the reason given;
// a stream never accepts a duplicate (same seq, same stamp) or a replay.
// Names (describe, *FieldName) are never null, for any input.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "fcs/core/validation.hpp"
#include "fuzz_bytes.hpp"

namespace {

using fcs::Rejection;
using fcs::ValidationConfig;
using fcs::Verdict;

[[noreturn]] void finding(const char* what, int field = -1) {
  std::fprintf(stderr, "fuzz_validation: FINDING: %s (field %d)\n", what, field);
  std::abort();
}

/// One field of a checked type: its value and its allowed closed interval.
struct Field {
  double v, lo, hi;
  bool finite() const { return std::isfinite(v); }
  bool inRange() const { return v >= lo && v <= hi; }
};
constexpr double kInf = std::numeric_limits<double>::infinity();
Field sym(double v, double max) { return {v, -max, max}; }

/// The verdict must follow from the fields alone.
void expectVerdict(const Verdict& got, const std::vector<Field>& fields, const char* (*name)(int)) {
  int first_not_finite = -1;
  bool all_ok = true;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!fields[i].finite() && first_not_finite < 0) first_not_finite = static_cast<int>(i);
    if (!fields[i].finite() || !fields[i].inRange()) all_ok = false;
  }
  if (got.ok() != all_ok) finding(got.ok() ? "accepted a bad field" : "rejected a valid sample", got.field);
  if (got.ok()) {
    if (got.field != -1) finding("accepted with a field index", got.field);
    return;
  }
  if (got.field < 0 || got.field >= static_cast<int>(fields.size())) finding("rejection names no field", got.field);
  const Field& f = fields[static_cast<std::size_t>(got.field)];
  switch (got.why) {
    case Rejection::kNotFinite:
      if (got.field != first_not_finite) finding("kNotFinite not on the first non-finite field", got.field);
      break;
    case Rejection::kOutOfRange:
      if (first_not_finite >= 0) finding("kOutOfRange while a field is not finite", got.field);
      if (f.inRange()) finding("kOutOfRange on a field within range", got.field);
      break;
    default: finding("a field check gave a stream rejection", got.field);
  }
  if (name(got.field) == nullptr) finding("field name is null", got.field);
}

ValidationConfig makeConfig(fcs::fuzz::Bytes& b) {
  ValidationConfig c;
  if (!b.flag()) return c;  // the defaults (config/failsafe.yaml's)
  for (double* v : {&c.alpha_beta_max_rad, &c.rate_max_radps, &c.phi_max_rad, &c.theta_max_rad,
                    &c.V_min_mps, &c.V_max_mps, &c.h_min_m, &c.h_max_m, &c.surface_max_rad, &c.thrust_max_N,
                    &c.max_future_s, &c.max_age_s})
    *v = b.real(*v == 0 ? 1 : std::abs(*v));
  return c;
}

void checkSensor(fcs::fuzz::Bytes& b, const ValidationConfig& c) {
  namespace ch = fcs::ch;
  fcs::SensorSample s;
  const double scale[ch::kCount] = {c.alpha_beta_max_rad, c.alpha_beta_max_rad, c.rate_max_radps, c.rate_max_radps,
                                    c.rate_max_radps,     c.phi_max_rad,        c.theta_max_rad,  4 * fcs::kPi,
                                    c.V_max_mps,          c.h_max_m,            c.surface_max_rad, c.surface_max_rad,
                                    c.surface_max_rad};
  for (int i = 0; i < ch::kCount; ++i) s.y[i] = b.real(scale[i]);
  s.thrust_N = b.real(c.thrust_max_N);
  s.t_s = b.real(100);
  const auto& y = s.y;
  const std::vector<Field> f = {
      sym(y[ch::kAlpha], c.alpha_beta_max_rad), sym(y[ch::kBeta], c.alpha_beta_max_rad),
      sym(y[ch::kP], c.rate_max_radps),         sym(y[ch::kQ], c.rate_max_radps),
      sym(y[ch::kR], c.rate_max_radps),         sym(y[ch::kPhi], c.phi_max_rad),
      sym(y[ch::kTheta], c.theta_max_rad),      {y[ch::kPsi], -kInf, kInf},  // psi: finite is enough
      {y[ch::kV], c.V_min_mps, c.V_max_mps},    {y[ch::kH], c.h_min_m, c.h_max_m},
      sym(y[ch::kServoA], c.surface_max_rad),   sym(y[ch::kServoE], c.surface_max_rad),
      sym(y[ch::kServoR], c.surface_max_rad),   {s.thrust_N, 0, c.thrust_max_N},
      {s.t_s, 0, kInf}};
  expectVerdict(fcs::checkSensor(s, c), f, fcs::sensorFieldName);
}

void checkEstimate(fcs::fuzz::Bytes& b, const ValidationConfig& c) {
  fcs::EkfOutput e;
  const double x_scale[5] = {c.alpha_beta_max_rad, c.alpha_beta_max_rad, c.rate_max_radps, c.rate_max_radps,
                             c.rate_max_radps};
  std::vector<Field> f;
  for (int i = 0; i < 5; ++i) f.push_back(sym(e.x_hat[i] = b.real(x_scale[i]), x_scale[i]));
  for (int i = 0; i < 5; ++i) f.push_back({e.P_diag[i] = b.real(1), 0, kInf});
  for (int i = 0; i < 5; ++i) f.push_back({e.innovation[i] = b.real(1), -kInf, kInf});
  f.push_back({e.nis = b.real(10), 0, kInf});
  const double t_s = b.real(100);
  f.push_back({t_s, 0, kInf});
  expectVerdict(fcs::checkEstimate(e, t_s, c), f, fcs::estimateFieldName);
}

void checkCommand(fcs::fuzz::Bytes& b, const ValidationConfig& c) {
  fcs::Vec3 d;
  std::vector<Field> f;
  for (int i = 0; i < 3; ++i) f.push_back(sym(d[i] = b.real(c.surface_max_rad), c.surface_max_rad));
  expectVerdict(fcs::checkCommand(d, c), f, fcs::commandFieldName);
}

void checkReference(fcs::fuzz::Bytes& b, const ValidationConfig& c) {
  fcs::Vec3 y_r;
  y_r[fcs::att::kPhi] = b.real(c.phi_max_rad);
  y_r[fcs::att::kAlpha] = b.real(c.alpha_beta_max_rad);
  y_r[fcs::att::kBeta] = b.real(c.alpha_beta_max_rad);
  const double t_s = b.real(100);
  std::vector<Field> f(4);
  f[fcs::att::kPhi] = sym(y_r[fcs::att::kPhi], c.phi_max_rad);
  f[fcs::att::kAlpha] = sym(y_r[fcs::att::kAlpha], c.alpha_beta_max_rad);
  f[fcs::att::kBeta] = sym(y_r[fcs::att::kBeta], c.alpha_beta_max_rad);
  f[3] = {t_s, 0, kInf};
  expectVerdict(fcs::checkReference(y_r, t_s, c), f, fcs::referenceFieldName);
}

void checkTime(fcs::fuzz::Bytes& b) {
  const double t_s = b.real(100);
  expectVerdict(fcs::checkTime(t_s), {{t_s, 0, kInf}}, fcs::timeFieldName);
}

/// The stream model: what the last accepted header was, and the resyncs so far.
struct StreamModel {
  bool any = false;
  fcs::SampleHeader last{};
  std::uint64_t resyncs = 0;
};

void checkStream(fcs::fuzz::Bytes& b, const ValidationConfig& c, fcs::StreamCheck& stream, StreamModel& m) {
  fcs::SampleHeader h;
  // Near the last accepted header most of the time (replays, duplicates, restarts), else anything.
  h.seq = b.flag() ? m.last.seq + static_cast<std::uint64_t>(static_cast<std::int64_t>(b.raw<std::int8_t>()))
                   : b.raw<std::uint64_t>();
  h.stamp_ns = b.flag() ? m.last.stamp_ns + static_cast<std::uint64_t>(static_cast<std::int64_t>(b.raw<std::int16_t>()))
                        : b.raw<std::uint64_t>();
  // Wrapping (unsigned) arithmetic: stamps near 2^63 must not overflow here.
  const std::int64_t now_ns =
      b.flag() ? static_cast<std::int64_t>(h.stamp_ns + static_cast<std::uint64_t>(std::int64_t{b.raw<std::int32_t>()}))
               : b.raw<std::int64_t>();
  const bool check_age = b.flag();
  const Verdict v = stream.check(h, now_ns, check_age, c);
  if (v.field != -1) finding("a stream verdict names a field", v.field);
  const bool replay_or_dup = m.any && h.seq <= m.last.seq && h.stamp_ns <= m.last.stamp_ns;
  // Re-derived in exact arithmetic; the validator works in doubles, so allow
  // its rounding (a few us at 2^64 ns) before calling a verdict wrong.
  const long double ahead_ns = static_cast<long double>(h.stamp_ns) - static_cast<long double>(now_ns);
  const long double slack =
      1e-15L * (static_cast<long double>(h.stamp_ns) + std::abs(static_cast<long double>(now_ns))) + 1;
  const bool future_limit = std::isfinite(c.max_future_s), age_limit = std::isfinite(c.max_age_s);
  const long double max_future_ns = static_cast<long double>(c.max_future_s) * 1e9L;
  const long double max_age_ns = static_cast<long double>(c.max_age_s) * 1e9L;
  switch (v.why) {
    case Rejection::kNone:
      if (future_limit && ahead_ns > max_future_ns + slack) finding("accepted a sample from the future");
      if (check_age && age_limit && -ahead_ns > max_age_ns + slack) finding("accepted a sample older than max_age_s");
      if (m.any && h.seq == m.last.seq && h.stamp_ns == m.last.stamp_ns) finding("accepted a duplicate (seq and stamp)");
      if (replay_or_dup) finding("accepted an old sequence number with no newer stamp (replay)");
      break;
    case Rejection::kDuplicate:
      if (!(m.any && h.seq == m.last.seq && h.stamp_ns <= m.last.stamp_ns)) finding("kDuplicate on a non-duplicate");
      break;
    case Rejection::kSeqRegress:
      if (!(m.any && h.seq < m.last.seq && h.stamp_ns <= m.last.stamp_ns)) finding("kSeqRegress on a newer sample");
      break;
    case Rejection::kFromFuture:
    case Rejection::kTooOld:
      if (v.why == Rejection::kFromFuture && future_limit && ahead_ns < max_future_ns - slack)
        finding("kFromFuture on a sample not ahead by max_future_s");
      if (v.why == Rejection::kTooOld && (!check_age || (age_limit && -ahead_ns < max_age_ns - slack)))
        finding("kTooOld on a young sample (or with the age check off)");
      break;
    default: finding("a stream check gave a field rejection");
  }
  if (fcs::describe(v.why) == nullptr) finding("describe() returned null");
  // The node accepts only when the fields passed too: sometimes it does not.
  if (v.ok() && b.flag()) {
    const bool restart = m.any && h.seq <= m.last.seq;
    stream.accept(h);
    m.any = true;
    m.last = h;
    if (restart) ++m.resyncs;
  }
  if (stream.resyncs() != m.resyncs) finding("resync count differs from the model");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fcs::fuzz::Bytes b(data, size);
  const ValidationConfig c = makeConfig(b);
  fcs::StreamCheck stream;
  StreamModel model;
  for (int op = 0; op < 64 && !b.empty(); ++op) {
    switch (b.byte() % 7) {
      case 0: checkSensor(b, c); break;
      case 1: checkEstimate(b, c); break;
      case 2: checkCommand(b, c); break;
      case 3: checkReference(b, c); break;
      case 4: checkTime(b); break;
      case 5: checkStream(b, c, stream, model); break;
      default: {  // names never null, for any value
        const int field = b.raw<std::int32_t>();
        for (const char* (*name)(int) : {fcs::sensorFieldName, fcs::estimateFieldName, fcs::commandFieldName,
                                          fcs::referenceFieldName, fcs::timeFieldName})
          if (name(field) == nullptr) finding("a field name function returned null", field);
        if (fcs::describe(static_cast<Rejection>(b.byte())) == nullptr) finding("describe() returned null");
      }
    }
  }
  return 0;
}
