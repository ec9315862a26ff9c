// The augmented EKF's model (bias_model.hpp): Jacobians against finite
// differences, and which states the paper scenario makes observable.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "fcs/core/bias_ekf.hpp"
#include "fcs/core/closed_loop.hpp"

namespace fcs {
namespace {

VecB someState() {
  VecB x;
  x << 0.09, -0.04, 0.3, -0.2, 0.15, 0.3, 0.06, 1.2, 100.0, 0.02, -0.01, 0.5, -0.4, 0.3, 0.03, 0.004, -0.003, 0.002,
      -0.001;
  return x;
}

TEST(BiasModel, JacobiansMatchCentralFiniteDifferences) {
  // GIVEN the augmented model at a state off trim, rolled and pitched, surfaces deflected
  const BiasModel model{AirframeConfig{}};
  const VecB x = someState();
  const Vec3 u(0.05, -0.07, 0.03);
  const KnownInputs k{21.0, 0.35, 0.08, 4.0};
  // WHEN its analytic Jacobians are compared with central differences of f
  const BiasModelJacobian jac = model.jacobian(x, u, k);
  MatB F_fd;
  MatB3 G_fd;
  const double h = 1e-6;
  for (int j = 0; j < bx::kCount; ++j) {
    VecB xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    F_fd.col(j) = (model.f(xp, u, k) - model.f(xm, u, k)) / (2 * h);
  }
  for (int j = 0; j < 3; ++j) {
    Vec3 up = u, um = u;
    up[j] += h;
    um[j] -= h;
    G_fd.col(j) = (model.f(x, up, k) - model.f(x, um, k)) / (2 * h);
  }
  // THEN every entry agrees to 1e-6 of the largest in its row (or 1e-8 absolute)
  for (int i = 0; i < bx::kCount; ++i) {
    const double scale = std::max(1.0, F_fd.row(i).cwiseAbs().maxCoeff());
    for (int j = 0; j < bx::kCount; ++j) EXPECT_NEAR(jac.F(i, j), F_fd(i, j), 1e-6 * scale) << "dF(" << i << "," << j << ")";
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(jac.Gu(i, j), G_fd(i, j), 1e-6 * scale) << "dG(" << i << "," << j << ")";
  }
  // (the new rows are not trivially zero: h_dot depends on alpha and beta, phi_dot on d_phi)
  EXPECT_GT(std::abs(jac.F(bx::kH, bx::kAlpha)), 10.0);
  EXPECT_GT(std::abs(jac.F(bx::kH, bx::kBeta)), 1.0);
  EXPECT_EQ(jac.F(bx::kPhi, bx::kDPhi), 1.0);
}

TEST(BiasModel, MeasurementAddsEachBiasToItsChannelOnly) {
  // GIVEN a state with biases WHEN it is measured THEN alpha beta q r read true + bias, p and the
  // noise-free channels read true
  const VecB x = someState();
  const Eigen::Matrix<double, bx::kMeas, 1> y = BiasModel::H() * x;
  EXPECT_DOUBLE_EQ(y[bx::kAlpha], x[bx::kAlpha] + x[bx::kBAlpha]);
  EXPECT_DOUBLE_EQ(y[bx::kBeta], x[bx::kBeta] + x[bx::kBBeta]);
  EXPECT_DOUBLE_EQ(y[bx::kP], x[bx::kP]);
  EXPECT_DOUBLE_EQ(y[bx::kQ], x[bx::kQ] + x[bx::kBQ]);
  EXPECT_DOUBLE_EQ(y[bx::kR], x[bx::kR] + x[bx::kBR]);
  for (int i = bx::kPhi; i <= bx::kH; ++i) EXPECT_DOUBLE_EQ(y[i], x[i]);
}

TEST(BiasEkf, AnIsolatedChannelNeverMovesTheEstimate) {
  // GIVEN two filters on the same level samples, one told q is isolated
  const EkfConfig cfg;
  BiasEkf used(cfg, AirframeConfig{}), isolated(cfg, AirframeConfig{});
  isolated.setIsolated(1u << xf::kQ);
  SensorSample m;
  m.y[ch::kAlpha] = m.y[ch::kTheta] = deg2rad(3);
  m.y[ch::kV] = 22;
  m.y[ch::kH] = 100;
  m.thrust_N = 5;
  BiasEkf isolated_bad = isolated;
  for (int k = 0; k < 200; ++k) {
    m.t_s = k * cfg.Ts_s;
    used.step(m);
    isolated.step(m);
    // WHEN a third reads q 30 deg/s off (a stuck or biased gyro) with q isolated
    SensorSample bad = m;
    bad.y[ch::kQ] += deg2rad(30);
    isolated_bad.step(bad);
  }
  // THEN the isolated filter's state does not depend on the q reading at all, bit for bit
  EXPECT_EQ(isolated.state(), isolated_bad.state());
  EXPECT_EQ(isolated_bad.output().outliers, 0u);
  // and its innovation of q still reports the reading against the prediction (for the FDI)
  EXPECT_NEAR(isolated_bad.output().innovation[xf::kQ] - isolated.output().innovation[xf::kQ], deg2rad(30), 1e-9);
  EXPECT_GT(isolated_bad.output().innovation_sd[xf::kQ], 0.0);
  // while a filter that uses q differs (it is informative)
  EXPECT_NE(used.state(), isolated.state());
}

// ---- Observability along the paper scenario --------------------------------
//
// The candidate model adds a p-gyro bias b_p (state 19) to the filter's 19
// states. Along the flown trajectory (truth, the measured known inputs) the
// information a window of samples carries is the Gramian
//   W = sum_k Psi_k' H' R^-1 H Psi_k,  Psi_{k+1} = (I + F_k Ts) Psi_k,
// and the posterior covariance of a filter without process noise that starts
// from the filter's P0 is (P0^-1 + W)^-1 (docs/estimation.md "Observability").
constexpr int kN = bx::kCount + 1;
constexpr int kBP = bx::kCount;
using MatN = Eigen::Matrix<double, kN, kN>;
using MatMN = Eigen::Matrix<double, bx::kMeas, kN>;

struct TrajectoryPoint {
  double t_s;
  VecB x;  // truth, model error and biases zero (F does not depend on them)
  Vec3 u;
  KnownInputs k;
};

const std::vector<TrajectoryPoint>& paperTrajectory() {
  static const std::vector<TrajectoryPoint> points = [] {
    ClosedLoopConfig c;
    c.ekf.augment = EkfAugment::kBias;
    ClosedLoop loop(c);
    std::vector<TrajectoryPoint> p;
    p.reserve(static_cast<std::size_t>(loop.totalSteps()));
    while (!loop.done()) {
      const ClosedLoopSample& s = loop.step();
      VecB x = VecB::Zero();
      x << s.truth.alpha_rad, s.truth.beta_rad, s.truth.x.segment<3>(rb::kP), s.truth.x.segment<3>(rb::kPhi),
          -s.truth.x[rb::kPd], VecB::Zero().tail<10>();
      const SensorSample& m = s.clean;
      p.push_back({s.truth.t_s, x, m.servo(), KnownInputs{m.V(), m.euler()[0], m.euler()[1], m.thrust_N}});
    }
    return p;
  }();
  return points;
}

/// The candidate model's pieces: the filter's F (b_p enters no dynamics), H with
/// b_p on the p channel, the filter's R, Q and P0 with b_p like the other biases.
struct Candidate {
  EkfConfig cfg;
  BiasEkf filter{cfg, AirframeConfig{}};
  MatN P0 = MatN::Zero(), Q = MatN::Zero();
  MatMN H = MatMN::Zero();
  Eigen::Matrix<double, bx::kMeas, bx::kMeas> R = filter.measurementCovariance();
  Candidate() {
    P0.topLeftCorner<bx::kCount, bx::kCount>() = filter.initialCovariance();
    P0(kBP, kBP) = cfg.bias_sigma0 * cfg.bias_sigma0;
    Q.topLeftCorner<bx::kCount, bx::kCount>() = filter.processNoise();
    Q(kBP, kBP) = Q(bx::kBQ, bx::kBQ);
    H.leftCols<bx::kCount>() = BiasModel::H();
    H(bx::kP, kBP) = 1.0;
  }
  MatN Phi(const TrajectoryPoint& p) const {
    MatN Phi = MatN::Identity();
    Phi.topLeftCorner<bx::kCount, bx::kCount>() += filter.model().jacobian(p.x, p.u, p.k).F * cfg.Ts_s;
    return Phi;
  }
};

using SigmaN = Eigen::Matrix<double, kN, 1>;

/// Without process noise: the Gramian of the samples in [t0, t1) and the
/// posterior sigma (P0^-1 + W)^-1 it leaves. frozen: every sample uses the
/// coefficients of the first (the local, time-invariant question).
SigmaN gramianSigma(double t0_s, double t1_s, bool frozen) {
  const Candidate c;
  const MatMN HtRinv = (c.R.inverse() * c.H).eval();
  MatN W = MatN::Zero(), Psi = MatN::Identity(), Phi0 = MatN::Zero();
  bool first = true;
  for (const TrajectoryPoint& p : paperTrajectory()) {
    if (p.t_s < t0_s || p.t_s >= t1_s) continue;
    if (first) Phi0 = c.Phi(p), first = false;
    W += (c.H * Psi).transpose() * HtRinv * Psi;
    Psi = (frozen ? Phi0 : c.Phi(p)) * Psi;
  }
  return (MatN(c.P0.inverse()) + W).inverse().diagonal().cwiseSqrt();
}

/// With the filter's process noise: the covariance recursion of the filter
/// (predict with Phi_k and Q, update with H and R at every sample) from t = 0,
/// its posterior sigma at t_s.
SigmaN filterSigma(double t_s) {
  const Candidate c;
  MatN P = c.P0;
  for (const TrajectoryPoint& p : paperTrajectory()) {
    if (p.t_s > t_s) break;
    const MatN Phi = c.Phi(p);
    P = Phi * P * Phi.transpose() + c.Q;
    const Eigen::Matrix<double, bx::kMeas, bx::kMeas> S = c.H * P * c.H.transpose() + c.R;
    const Eigen::Matrix<double, kN, bx::kMeas> K = P * c.H.transpose() * S.inverse();
    P = (MatN::Identity() - K * c.H) * P;
    P = 0.5 * (P + P.transpose()).eval();
  }
  return P.diagonal().cwiseSqrt();
}

TEST(BiasEkfObservability, PaperScenarioResolvesVaneAndPitchYawGyroBiasesButNotTheRollGyroBias) {
  // GIVEN the paper scenario's trajectory WHEN the information of its samples is gathered
  const SigmaN g_tv = gramianSigma(12.0, 60.0, false), g_frozen = gramianSigma(20.0, 30.0, true);
  const SigmaN f12 = filterSigma(12.0), f20 = filterSigma(20.0), f40 = filterSigma(40.0), f60 = filterSigma(60.0);
  const Candidate c;
  const auto prior = [&](int i) { return std::sqrt(c.P0(i, i)); };
  // THEN, frozen at one point of the turn (time-invariant, no process noise), the
  // alpha vane and the q r gyro biases are learned but the p gyro bias is not: a
  // constant p offset reads on phi as the phi-kinematics disturbance d_phi
  EXPECT_GE(g_frozen[kBP], 0.95 * prior(kBP));
  for (int i : {bx::kBAlpha, bx::kBQ, bx::kBR}) EXPECT_LE(g_frozen[i], 0.35 * prior(i)) << "state " << i;
  // and the beta vane bias barely (at a constant bank only cos(phi) alpha + sin(phi) beta reaches h_dot)
  EXPECT_GE(g_frozen[bx::kBBeta], 0.8 * prior(bx::kBBeta));
  // THEN along the flown (time-varying) trajectory without process noise every bias, b_p too,
  // is pinned down to the noise average: b_p only through the drift of dF/dp, which
  // a constant model error would have to follow
  for (int i = bx::kBAlpha; i < kN; ++i) EXPECT_LE(g_tv[i], 0.15 * prior(i)) << "state " << i;
  // THEN the filter itself (model error drifting as its random walk allows) learns
  // b_alpha, b_q, b_r by noise-on and keeps them; b_beta weakly, better after the
  // roll reversal at 40 s; b_p never: its sigma grows with its walk
  for (int i : {bx::kBAlpha, bx::kBQ, bx::kBR}) {
    EXPECT_LE(f12[i], 0.3 * prior(i)) << "state " << i;
    EXPECT_LE(f60[i], 0.3 * prior(i)) << "state " << i;
  }
  EXPECT_LE(f60[bx::kBBeta], 0.6 * prior(bx::kBBeta));
  EXPECT_LT(f60[bx::kBBeta], 0.8 * f40[bx::kBBeta]);
  EXPECT_GE(f20[kBP], prior(kBP));
  EXPECT_GT(f60[kBP], f20[kBP]);
  // (and the model-error states are learned too: d_phi to a fraction of its prior)
  EXPECT_LE(f60[bx::kDPhi], 0.25 * prior(bx::kDPhi));
}

}  // namespace
}  // namespace fcs
