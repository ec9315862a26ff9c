#include "fcs/core/trim.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <vector>

namespace fcs {
namespace {

using Vec5u = Eigen::Matrix<double, 5, 1>;

Vec12 levelState(double V, double alpha, double h) {
  Vec12 x = Vec12::Zero();
  x.segment<3>(rb::kU) = bodyVelocity(V, alpha, 0.0);
  x[rb::kTheta] = alpha;
  x[rb::kPd] = -h;
  return x;
}

// unknowns z = [alpha, de, T, da, dr]; residual = [u_dot, w_dot, q_dot, p_dot, r_dot]
Vec5u trimResidual(const Airframe& af, const TrimCondition& c, const Vec5u& z) {
  const Vec12 x = levelState(c.V_mps, z[0], c.h_m);
  const Vec3 delta(z[3], z[1], z[4]);
  const Vec12 dx = rigidBodyDerivative(af, x, delta, z[2]);
  Vec5u r;
  r << dx[rb::kU], dx[rb::kW], dx[rb::kQ], dx[rb::kP], dx[rb::kR];
  return r;
}

Mode makeMode(std::complex<double> l) {
  Mode m;
  m.re = l.real();
  m.im = std::abs(l.imag());
  m.wn = std::abs(l);
  m.zeta = m.wn > 0.0 ? -m.re / m.wn : 0.0;
  return m;
}

std::array<std::complex<double>, 4> eigen4(const Mat12& A, const std::array<int, 4>& idx) {
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) M(i, j) = A(idx[i], idx[j]);
  Eigen::EigenSolver<Eigen::Matrix4d> es(M, false);
  std::array<std::complex<double>, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = es.eigenvalues()[i];
  return out;
}

}  // namespace

TrimResult trimLevel(const Airframe& af, const TrimCondition& c) {
  const AirframeConfig& cfg = af.config();
  // Initial guess: lift = weight, zero pitching moment from the linear model.
  const double qS = af.qbar(c.V_mps) * cfg.S_m2;
  const double CL_req = cfg.mass_kg * cfg.g_mps2 / qS;
  Vec5u z;
  z << (CL_req / af.scale().CL - cfg.aero.CL0) / cfg.aero.CLa, 0.0, 0.1 * cfg.mass_kg * cfg.g_mps2, 0.0, 0.0;
  TrimResult result;
  for (int it = 0; it < 50; ++it) {
    const Vec5u r = trimResidual(af, c, z);
    result.iterations = it;
    result.residual = r.cwiseAbs().maxCoeff();
    if (result.residual < 1e-12) break;
    Eigen::Matrix<double, 5, 5> Jac;
    for (int j = 0; j < 5; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(z[j]));
      Vec5u zp = z, zm = z;
      zp[j] += h;
      zm[j] -= h;
      Jac.col(j) = (trimResidual(af, c, zp) - trimResidual(af, c, zm)) / (2.0 * h);
    }
    z -= Jac.partialPivLu().solve(r);
  }
  // Converged: the equations hold (to 1e-9), and as a level flight: the nose ahead of the
  // velocity (|alpha| < 90 deg) and the propeller pushing (T >= 0). Far below stall Newton
  // finds roots that are neither (0.1 m/s: alpha 5440 rad, T -275 N), once reported converged.
  result.converged = result.residual < 1e-9 && std::abs(z[0]) < 0.5 * kPi && z[2] >= 0.0;
  result.V_mps = c.V_mps;
  result.alpha_rad = z[0];
  result.theta_rad = z[0];
  result.surface_rad = Vec3(z[3], z[1], z[4]);
  result.thrust_N = z[2];
  result.x = levelState(c.V_mps, z[0], c.h_m);
  return result;
}

PlantState trimPlantState(const TrimResult& trim, const ActuatorConfig& actuator) {
  PlantState s = PlantState::Zero();
  s.head<12>() = trim.x;
  s.segment<3>(12) = trim.surface_rad - Vec3::Constant(actuator.bias_rad);
  return s;
}

Linearization linearize(const Airframe& af, const TrimResult& trim) {
  Linearization lin;
  const auto f = [&](const Vec12& x, const Vec3& d) { return rigidBodyDerivative(af, x, d, trim.thrust_N); };
  for (int j = 0; j < 12; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(trim.x[j]));
    Vec12 xp = trim.x, xm = trim.x;
    xp[j] += h;
    xm[j] -= h;
    lin.A.col(j) = (f(xp, trim.surface_rad) - f(xm, trim.surface_rad)) / (2.0 * h);
  }
  for (int j = 0; j < 3; ++j) {
    const double h = 1e-7;
    Vec3 dp = trim.surface_rad, dm = trim.surface_rad;
    dp[j] += h;
    dm[j] -= h;
    lin.B.col(j) = (f(trim.x, dp) - f(trim.x, dm)) / (2.0 * h);
  }
  return lin;
}

Modes classifyModes(const Mat12& A) {
  using C = std::complex<double>;
  const auto by_magnitude = [](C a, C b) { return std::abs(a) > std::abs(b); };
  Modes m;
  auto lon = eigen4(A, {rb::kU, rb::kW, rb::kQ, rb::kTheta});
  std::sort(lon.begin(), lon.end(), by_magnitude);
  m.short_period = makeMode(lon[0]);
  m.phugoid = makeMode(lon[2]);

  const auto lat = eigen4(A, {rb::kV, rb::kP, rb::kR, rb::kPhi});
  std::vector<C> real_roots, complex_roots;
  for (const C& l : lat) (std::abs(l.imag()) > 1e-9 ? complex_roots : real_roots).push_back(l);
  std::sort(real_roots.begin(), real_roots.end(), by_magnitude);
  if (!complex_roots.empty()) m.dutch_roll = makeMode(complex_roots.front());
  if (real_roots.size() >= 2) {
    m.roll = makeMode(real_roots.front());
    m.spiral = makeMode(real_roots.back());
  }
  return m;
}

}  // namespace fcs
