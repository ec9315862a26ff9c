#include "fcs/core/fdi.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fcs {

const char* fdiTestName(FdiTest test) {
  switch (test) {
    case FdiTest::kNone: return "none";
    case FdiTest::kCusum: return "bias/drift";
    case FdiTest::kChi2: return "noise";
    case FdiTest::kStuck: return "stuck";
    case FdiTest::kDelay: return "delay";
  }
  return "unknown";
}

const char* fdiChannelName(int channel) {
  static const char* const kNames[5] = {"alpha", "beta", "p", "q", "r"};
  return channel >= 0 && channel < 5 ? kNames[channel] : "unknown";
}

std::uint16_t isolationCode(std::uint8_t isolated, const std::array<FdiTest, 5>& cause) {
  std::uint16_t code = 0;
  for (int i = 0; i < 5; ++i)
    if (isolated >> i & 1u) code = static_cast<std::uint16_t>(code | (static_cast<unsigned>(cause[static_cast<std::size_t>(i)]) & 7u) << (3 * i));
  return code;
}

const char* isolationText(std::uint16_t code, char* buf, std::size_t size) {
  if (size == 0) return buf;
  buf[0] = '\0';
  std::size_t n = 0;
  for (int i = 0; i < 5; ++i) {
    const unsigned c = code >> (3 * i) & 7u;
    if (c == 0) continue;
    const int w = std::snprintf(buf + n, size - n, "%s%s %s", n ? ", " : "", fdiChannelName(i),
                                fdiTestName(static_cast<FdiTest>(c)));
    if (w < 0 || static_cast<std::size_t>(w) >= size - n) break;
    n += static_cast<std::size_t>(w);
  }
  return buf;
}

ChannelFdi::ChannelFdi(const FdiConfig& config, double Ts_s, const Vec5& sigma_meas)
    : config_(config),
      Ts_s_(Ts_s),
      live_var_(config.stuck_live_fraction * 2.0 * sigma_meas.cwiseAbs2()),
      chi2_gain_(std::min(1.0, Ts_s / config.chi2_window_s)),
      delay_forget_(std::max(0.0, 1.0 - Ts_s / config.delay_window_s)),
      diff_gain_(std::min(1.0, Ts_s / config.chi2_window_s)) {
  for (Vec3& p : out_.peak_ratio) p.setZero();  // (an Eigen vector's default constructor leaves it unset)
}

FdiTest ChannelFdi::firing(const FdiChannelState& s, double f) const {
  // f = 1: detection; f = recover_fraction: what a returning channel must stay below.
  if (s.repeats >= (f < 1.0 ? 1 : config_.stuck_samples)) return FdiTest::kStuck;
  if (std::max(s.cusum_hi, s.cusum_lo) >= f * config_.cusum_threshold) return FdiTest::kCusum;
  // The chi^2 mean is 1 when consistent: the fraction applies to its excess over 1.
  if (s.chi2_mean > 1.0 + f * (config_.chi2_threshold - 1.0)) return FdiTest::kChi2;
  if (s.delay_glr > f * config_.delay_threshold) return FdiTest::kDelay;
  return FdiTest::kNone;
}

const FdiOutput& ChannelFdi::step(const Vec5& z, const Vec5& x_hat, const Vec5& reading) {
  out_.newly_isolated = 0;
  out_.recovered = 0;
  if (!config_.enabled) return out_;
  const double clip2 = config_.clip_sigma * config_.clip_sigma;
  for (int i = 0; i < 5; ++i) {
    FdiChannelState& s = state_[static_cast<std::size_t>(i)];
    const double zi = z[i];
    // Clamped at the threshold: past it the verdict is made, and a long fault must not lengthen the return.
    const double h = config_.cusum_threshold;
    s.cusum_hi = std::clamp(s.cusum_hi + zi - config_.cusum_slack, 0.0, h);
    s.cusum_lo = std::clamp(s.cusum_lo - zi - config_.cusum_slack, 0.0, h);
    s.chi2_mean += chi2_gain_ * (std::min(zi * zi, clip2) - s.chi2_mean);
    if (s.primed) {
      // A delayed reading lags: nu ~ -tau dx/dt, so z correlates with minus the estimate's rate g.
      const double g = (x_hat[i] - s.prev_estimate) / Ts_s_;
      s.delay_num = delay_forget_ * s.delay_num + zi * g;
      s.delay_den = delay_forget_ * s.delay_den + g * g;
      s.delay_glr = s.delay_num < 0.0 && s.delay_den > 0.0 ? s.delay_num * s.delay_num / s.delay_den : 0.0;
      const double d = reading[i] - s.prev_reading;
      if (d == 0.0) {
        // Repeats count only on a channel seen to carry its noise: a noise-free reading that holds still is no fault.
        s.repeats = s.diff_var >= live_var_[i] ? s.repeats + 1 : 0;
      } else {
        s.repeats = 0;
        s.diff_var += diff_gain_ * (d * d - s.diff_var);
      }
    }
    s.prev_reading = reading[i];
    s.prev_estimate = x_hat[i];
    s.primed = true;

    const std::uint8_t bit = static_cast<std::uint8_t>(1u << i);
    auto& cause = out_.cause[static_cast<std::size_t>(i)];
    if (!(out_.isolated & bit)) {
      Vec3& peak = out_.peak_ratio[static_cast<std::size_t>(i)];
      peak[0] = std::max(peak[0], std::max(s.cusum_hi, s.cusum_lo) / config_.cusum_threshold);
      peak[1] = std::max(peak[1], s.chi2_mean / config_.chi2_threshold);
      peak[2] = std::max(peak[2], s.delay_glr / config_.delay_threshold);
      const FdiTest t = firing(s, 1.0);
      if (t != FdiTest::kNone) {
        out_.isolated |= bit;
        out_.newly_isolated |= bit;
        cause = t;
        ++out_.isolations;
        s.consistent_s = 0.0;
      }
    } else {
      s.consistent_s = firing(s, config_.recover_fraction) == FdiTest::kNone ? s.consistent_s + Ts_s_ : 0.0;
      if (s.consistent_s + 1e-9 >= config_.recover_s) {
        out_.isolated = static_cast<std::uint8_t>(out_.isolated & ~bit);
        out_.recovered |= bit;
        cause = FdiTest::kNone;
        // The channel starts afresh: its sums were built while it was wrong.
        const FdiChannelState fresh{};
        s.cusum_hi = fresh.cusum_hi;
        s.cusum_lo = fresh.cusum_lo;
        s.chi2_mean = fresh.chi2_mean;
        s.delay_num = fresh.delay_num;
        s.delay_den = fresh.delay_den;
        s.delay_glr = fresh.delay_glr;
        s.consistent_s = 0.0;
      }
    }
  }
  return out_;
}

}  // namespace fcs
