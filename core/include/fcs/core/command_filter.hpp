#pragma once
// Second-order command filter with magnitude and rate limits (Farrell et al.,
// "Command filtered backstepping"), per channel:
//   x1_dot = x2
//   x2_dot = S_A( 2 zeta wn ( S_R( wn / (2 zeta) (S_M(u) - x1) ) - x2 ) )
// giving the filtered command x1 and its derivative x2 (S_A: optional
// acceleration limit, an addition to Farrell's form). Integrated with RK4
// over one sample, the input held.
#include "fcs/core/types.hpp"

namespace fcs {

struct CommandFilterConfig {
  double wn_radps = 8.0;
  double zeta = 1.0;
  Vec3 magnitude_limit = Vec3::Constant(1e9);  ///< |output| limit per channel (same unit as input)
  Vec3 rate_limit = Vec3::Constant(1e9);       ///< |output rate| limit per channel (unit/s)
  /// |output acceleration| limit per channel (unit/s^2). Not in Farrell's filter
  /// (set it to infinity for the paper's form); see DtibsConfig::filter1.
  Vec3 accel_limit = Vec3::Constant(1e9);
};

class CommandFilter {
 public:
  CommandFilter(const CommandFilterConfig& config, double Ts_s);

  void reset(const Vec3& value);
  /// Advances one sample with input u; returns the new filtered value.
  void step(const Vec3& u);
  const Vec3& value() const { return x_; }
  const Vec3& rate() const { return xdot_; }

 private:
  CommandFilterConfig config_;
  double Ts_;
  Vec3 x_ = Vec3::Zero(), xdot_ = Vec3::Zero();
};

}  // namespace fcs
