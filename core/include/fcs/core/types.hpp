#pragma once
// Fixed-size types and unit helpers shared by every core component.
// Conventions: SI units, angles in rad, body axes FRD, NED earth axes.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fcs {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Mat53 = Eigen::Matrix<double, 5, 3>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using Mat12x3 = Eigen::Matrix<double, 12, 3>;

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

/// Index of each of the 12 rigid-body states in a Vec12:
/// p_N [pn pe pd] (m, NED), v_B [u v w] (m/s, body), Euler [phi theta psi] (rad),
/// omega_B [p q r] (rad/s, body).
namespace rb {
enum Index : int { kPn = 0, kPe, kPd, kU, kV, kW, kPhi, kTheta, kPsi, kP, kQ, kR };
}

/// Surface order used everywhere: [delta_a, delta_e, delta_r] (rad).
/// delta_a > 0 right wing down, delta_e > 0 trailing edge down, delta_r > 0 trailing edge left.
namespace surf {
enum Index : int { kAileron = 0, kElevator, kRudder };
}

/// Order of the estimator state x_F = [alpha beta p q r] (spec: EKF section).
namespace xf {
enum Index : int { kAlpha = 0, kBeta, kP, kQ, kR };
}

/// Order of the outer-loop state x1 = [phi alpha beta] and reference y_r.
namespace att {
enum Index : int { kPhi = 0, kAlpha, kBeta };
}

}  // namespace fcs
