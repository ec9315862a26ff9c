#pragma once
// Fault detection and isolation on the EKF's noisy channels alpha beta p q r
// (issue 15 part 3). Stepped once per measurement update with the filter's
// normalised innovations z_i = nu_i / sqrt(S_ii), its estimate and the raw
// reading. Four tests per channel, each for the fault kinds it sees first:
//   CUSUM (two-sided, on z):         bias step, drift (ramp)
//   windowed chi^2 (mean of z^2):    noise increase
//   variance collapse (raw reading): stuck sensor (the reading repeats exactly
//                                    after it was seen to carry its noise)
//   delay GLR:                       extra delay, innovation correlated with
//                                    minus the estimate's rate (nu ~ -tau dy/dt)
// A test above its threshold isolates the channel (the EKF stops using it);
// it returns once every test stayed below recover_fraction x its threshold
// (the chi^2 mean: x its excess over 1) for recover_s. Thresholds: config/failsafe.yaml, chosen from the fault-free
// Monte Carlo (docs/fault-tolerance.md "Fault detection and isolation").
#include <array>
#include <cstddef>
#include <cstdint>

#include "fcs/core/types.hpp"

namespace fcs {

struct FdiConfig {
  bool enabled = true;
  double cusum_slack = 0.5;        ///< k of the CUSUM, in innovation sigmas per sample
  double cusum_threshold = 50.0;   ///< h of the CUSUM (sigmas)
  double chi2_window_s = 1.0;      ///< time constant of the exponential mean of z^2
  double chi2_threshold = 2.0;     ///< that mean above this: noise increase (1 when consistent)
  double clip_sigma = 4.0;         ///< z^2 enters the chi^2 mean clipped to clip_sigma^2 (a gated spike weighs little)
  int stuck_samples = 10;          ///< the reading repeating this many samples in a row ...
  double stuck_live_fraction = 0.25;  ///< ... after its sample-to-sample variance was >= this x 2 sigma^2
  double delay_window_s = 0.5;     ///< time constant of the delay GLR's sums
  double delay_threshold = 80.0;   ///< GLR statistic (chi^2 with 1 dof for white innovations; the model's error makes it larger)
  double recover_s = 2.0;          ///< every test this long below recover_fraction x threshold: the channel returns
  double recover_fraction = 0.5;
};

/// The test that isolated a channel (msg::FdiTest has the same order).
enum class FdiTest : std::uint8_t { kNone = 0, kCusum, kChi2, kStuck, kDelay };
/// What the test names: "bias/drift", "noise", "stuck", "delay".
const char* fdiTestName(FdiTest test);

/// Channel names of the FDI, in x_F order: "alpha", "beta", "p", "q", "r".
const char* fdiChannelName(int channel);

/// The isolated channels and their causes in 15 bits (3 per channel, FdiTest; 0: used), for an
/// atomic handover to another thread (the node's health report).
std::uint16_t isolationCode(std::uint8_t isolated, const std::array<FdiTest, 5>& cause);
/// "q stuck, alpha bias/drift" from an isolationCode (empty: none); writes at most size - 1
/// characters into buf (no allocation) and returns buf.
const char* isolationText(std::uint16_t code, char* buf, std::size_t size);

struct FdiChannelState {
  double cusum_hi = 0.0, cusum_lo = 0.0;  ///< the two CUSUM sums (sigmas)
  double chi2_mean = 1.0;                 ///< exponential mean of clipped z^2
  double delay_num = 0.0, delay_den = 0.0;  ///< sums of z g and g^2 (g: estimate rate / sqrt S)
  double delay_glr = 0.0;                 ///< num^2 / den when num < 0 (a lag), else 0
  double diff_var = 0.0;                  ///< exponential mean of the reading's squared differences (not over repeats)
  int repeats = 0;                        ///< samples in a row the reading repeated exactly
  double prev_reading = 0.0, prev_estimate = 0.0;
  bool primed = false;                    ///< prev_* hold a sample
  double consistent_s = 0.0;              ///< isolated: time every test has been back below recovery level
};

struct FdiOutput {
  std::uint8_t isolated = 0;              ///< bit i: channel i of x_F (alpha beta p q r) isolated
  std::array<FdiTest, 5> cause{};         ///< the test that isolated each channel (kNone: not isolated)
  std::uint8_t newly_isolated = 0;        ///< isolated at this step
  std::uint8_t recovered = 0;             ///< returned at this step
  std::uint64_t isolations = 0;           ///< isolations so far (every channel)
  /// The largest value of each test's statistic over the run, per channel, as a fraction of its
  /// threshold (the margins of docs/fault-tolerance.md): cusum, chi2, delay.
  std::array<Vec3, 5> peak_ratio{};
};

class ChannelFdi {
 public:
  ChannelFdi(const FdiConfig& config, double Ts_s, const Vec5& sigma_meas);

  /// z: normalised innovations; x_hat: the estimate after this update; reading: the raw measurement.
  const FdiOutput& step(const Vec5& z, const Vec5& x_hat, const Vec5& reading);
  const FdiOutput& output() const { return out_; }
  const FdiChannelState& channel(int i) const { return state_[static_cast<std::size_t>(i)]; }
  const FdiConfig& config() const { return config_; }

 private:
  FdiTest firing(const FdiChannelState& s, double fraction) const;

  FdiConfig config_;
  double Ts_s_;
  Vec5 live_var_;        ///< stuck_live_fraction x 2 sigma^2 per channel
  double chi2_gain_, delay_forget_, diff_gain_;
  std::array<FdiChannelState, 5> state_{};
  FdiOutput out_;
};

}  // namespace fcs
