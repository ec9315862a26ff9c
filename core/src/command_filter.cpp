#include "fcs/core/command_filter.hpp"

#include <algorithm>

#include "fcs/core/rk4.hpp"

namespace fcs {

CommandFilter::CommandFilter(const CommandFilterConfig& config, double Ts_s) : config_(config), Ts_(Ts_s) {}

void CommandFilter::reset(const Vec3& value) {
  x_ = value.cwiseMax(-config_.magnitude_limit).cwiseMin(config_.magnitude_limit);
  xdot_.setZero();
}

void CommandFilter::step(const Vec3& u) {
  const Vec3 u_sat = u.cwiseMax(-config_.magnitude_limit).cwiseMin(config_.magnitude_limit);
  const double wn = config_.wn_radps, zeta = config_.zeta;
  using S6 = Eigen::Matrix<double, 6, 1>;
  S6 s;
  s << x_, xdot_;
  s = rk4Step(s, Ts_, [&](const S6& z) {
    S6 d;
    for (int i = 0; i < 3; ++i) {
      const double rate_cmd = std::clamp(wn / (2.0 * zeta) * (u_sat[i] - z[i]), -config_.rate_limit[i],
                                         config_.rate_limit[i]);
      d[i] = z[3 + i];
      d[3 + i] = std::clamp(2.0 * zeta * wn * (rate_cmd - z[3 + i]), -config_.accel_limit[i], config_.accel_limit[i]);
    }
    return d;
  });
  x_ = s.head<3>();
  xdot_ = s.tail<3>();
}

}  // namespace fcs
