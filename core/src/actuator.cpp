#include "fcs/core/actuator.hpp"

#include <algorithm>

namespace fcs {

Eigen::Matrix<double, 6, 1> actuatorDerivative(const ActuatorConfig& c, const Eigen::Matrix<double, 6, 1>& dv,
                                               const Vec3& u_cmd) {
  Eigen::Matrix<double, 6, 1> out;
  for (int i = 0; i < 3; ++i) {
    const double d = dv[i], v = dv[3 + i];
    const double u = std::clamp(u_cmd[i], -c.position_limit_rad, c.position_limit_rad);
    out[i] = std::clamp(v, -c.rate_limit_radps, c.rate_limit_radps);
    out[3 + i] = c.wn_radps * c.wn_radps * (u - d) - 2.0 * c.zeta * c.wn_radps * v;
  }
  return out;
}

void applyPositionStop(const ActuatorConfig& c, Eigen::Matrix<double, 6, 1>& dv) {
  for (int i = 0; i < 3; ++i) {
    if (dv[i] > c.position_limit_rad) {
      dv[i] = c.position_limit_rad;
      dv[3 + i] = std::min(dv[3 + i], 0.0);
    } else if (dv[i] < -c.position_limit_rad) {
      dv[i] = -c.position_limit_rad;
      dv[3 + i] = std::max(dv[3 + i], 0.0);
    }
  }
}

}  // namespace fcs
