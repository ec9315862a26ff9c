// propagateCovariance + kalmanUpdate against a textbook Kalman filter.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "fcs/core/kalman.hpp"
#include "fcs/core/random.hpp"

namespace fcs {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

template <int R, int C>
Eigen::Matrix<double, R, C> randomMatrix(Rng& rng) {
  Eigen::Matrix<double, R, C> M;
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) M(i, j) = 2.0 * rng.uniform() - 1.0;
  return M;
}

template <int N>
Eigen::Matrix<double, N, N> randomSpd(Rng& rng, double scale) {
  const Eigen::Matrix<double, N, N> A = randomMatrix<N, N>(rng);
  return scale * (A * A.transpose() + 0.2 * Eigen::Matrix<double, N, N>::Identity());
}

template <int N>
Eigen::Matrix<double, N, 1> correlatedNormal(Rng& rng, const Eigen::Matrix<double, N, N>& L) {
  Eigen::Matrix<double, N, 1> w;
  for (int i = 0; i < N; ++i) w[i] = rng.normal();
  return L * w;
}

// A random linear system x+ = Phi x + G wu + wx, y = x + v, Phi with spectral radius 0.95.
struct LinearSystem {
  Mat5 Phi;
  Mat53 G;
  Mat3 Qu;
  Mat5 Qx, R;
};

LinearSystem randomStableSystem(std::uint64_t seed) {
  Rng rng(seed);
  LinearSystem s;
  const Mat5 A = randomMatrix<5, 5>(rng);
  const double radius = Eigen::EigenSolver<Mat5>(A, false).eigenvalues().cwiseAbs().maxCoeff();
  s.Phi = 0.95 / radius * A;
  s.G = randomMatrix<5, 3>(rng);
  s.Qu = randomSpd<3>(rng, 0.05);
  s.Qx = randomSpd<5>(rng, 0.01);
  s.R = randomSpd<5>(rng, 0.1);
  return s;
}

// The textbook filter, written with dynamic matrices, a general H and an explicit inverse.
struct TextbookKalman {
  MatrixXd Phi, G, Qu, Qx, R, H;
  VectorXd x;
  MatrixXd P;
  double nis = 0.0;

  void step(const VectorXd& y) {
    const VectorXd x_prior = Phi * x;
    const MatrixXd P_prior = Phi * P * Phi.transpose() + G * Qu * G.transpose() + Qx;
    const MatrixXd S = H * P_prior * H.transpose() + R;
    const MatrixXd S_inv = S.inverse();
    const MatrixXd K = P_prior * H.transpose() * S_inv;
    const VectorXd nu = y - H * x_prior;
    x = x_prior + K * nu;
    P = (MatrixXd::Identity(5, 5) - K * H) * P_prior;
    nis = nu.dot(S_inv * nu);
  }
};

struct CoreKalman {
  Vec5 x;
  Mat5 P;
  double nis = 0.0;
  void step(const LinearSystem& s, const Vec5& y, bool joseph) {
    const Mat5 P_prior = propagateCovariance(P, s.Phi, s.G, s.Qu, s.Qx);
    const KalmanUpdate u = kalmanUpdate(s.Phi * x, P_prior, y, s.R, joseph);
    x = u.x;
    P = u.P;
    nis = u.nis;
  }
};

TEST(Kalman, CoreEquationsMatchTextbookFilterOver200Steps) {
  // GIVEN a random stable 5-state system and its simulated measurements
  const LinearSystem s = randomStableSystem(7);
  Rng rng(99);
  const Mat5 Lx = s.Qx.llt().matrixL(), Lr = s.R.llt().matrixL();
  const Mat3 Lu = s.Qu.llt().matrixL();
  Vec5 truth = Vec5::Constant(0.5);

  TextbookKalman ref{s.Phi, s.G, s.Qu, s.Qx, s.R, MatrixXd::Identity(5, 5), VectorXd::Zero(5), MatrixXd(s.R)};
  CoreKalman joseph{Vec5::Zero(), s.R}, simple{Vec5::Zero(), s.R};
  double max_dx_j = 0, max_dP_j = 0, max_dx_s = 0, max_dP_s = 0, max_nis = 0;
  for (int k = 0; k < 200; ++k) {
    truth = s.Phi * truth + s.G * correlatedNormal<3>(rng, Lu) + correlatedNormal<5>(rng, Lx);
    const Vec5 y = truth + correlatedNormal<5>(rng, Lr);
    // WHEN the core equations and the textbook filter process the same measurements
    ref.step(y);
    joseph.step(s, y, true);
    simple.step(s, y, false);
    // THEN state, covariance and NIS agree to 1e-10 at every step
    max_dx_j = std::max(max_dx_j, (joseph.x - ref.x).cwiseAbs().maxCoeff());
    max_dP_j = std::max(max_dP_j, (joseph.P - ref.P).cwiseAbs().maxCoeff());
    max_dx_s = std::max(max_dx_s, (simple.x - ref.x).cwiseAbs().maxCoeff());
    max_dP_s = std::max(max_dP_s, (simple.P - ref.P).cwiseAbs().maxCoeff());
    max_nis = std::max({max_nis, std::abs(joseph.nis - ref.nis), std::abs(simple.nis - ref.nis)});
  }
  EXPECT_LT(max_dx_j, 1e-10);
  EXPECT_LT(max_dP_j, 1e-10);
  EXPECT_LT(max_dx_s, 1e-10);
  EXPECT_LT(max_dP_s, 1e-10);
  EXPECT_LT(max_nis, 1e-10);
  // and the filter is not trivially at zero
  EXPECT_GT(ref.x.norm(), 1e-3);
}

TEST(Kalman, JosephAndSimpleFormsAgreeForOptimalGain) {
  // GIVEN one prior and one measurement WHEN updating in Joseph and in simple form
  Rng rng(3);
  const Mat5 P_prior = randomSpd<5>(rng, 0.3), R = randomSpd<5>(rng, 0.1);
  const Vec5 x_prior = randomMatrix<5, 1>(rng), y = randomMatrix<5, 1>(rng);
  const KalmanUpdate a = kalmanUpdate(x_prior, P_prior, y, R, true);
  const KalmanUpdate b = kalmanUpdate(x_prior, P_prior, y, R, false);
  // THEN the posteriors agree (the gain is the optimal one) and the covariance shrank
  EXPECT_LT((a.x - b.x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.P - b.P).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.innovation - (y - x_prior)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(a.P.trace(), P_prior.trace());
  // and the update really changed the covariance, so the agreement is not vacuous
  EXPECT_GT((a.P - P_prior).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Kalman, PropagateCovarianceIsPhiPPhiTPlusGQuGTPlusQx) {
  Rng rng(5);
  const Mat5 P = randomSpd<5>(rng, 1.0), Phi = randomMatrix<5, 5>(rng), Qx = randomSpd<5>(rng, 0.1);
  const Mat53 G = randomMatrix<5, 3>(rng);
  const Mat3 Qu = randomSpd<3>(rng, 0.2);
  const Mat5 expected = Phi * P * Phi.transpose() + G * Qu * G.transpose() + Qx;
  EXPECT_LT((propagateCovariance(P, Phi, G, Qu, Qx) - expected).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(Kalman, MeanNisOfConsistentFilterIsStateDimension) {
  // GIVEN a filter whose assumed Q, R are the true noise covariances
  const LinearSystem s = randomStableSystem(17);
  Rng rng(2024);
  const Mat5 Lx = s.Qx.llt().matrixL(), Lr = s.R.llt().matrixL();
  const Mat3 Lu = s.Qu.llt().matrixL();
  Vec5 truth = Vec5::Zero();
  CoreKalman kf{Vec5::Zero(), s.Qx};
  // WHEN it runs on the simulated model (the first 200 steps discarded as transient)
  const int burn_in = 200, N = 20000;
  double sum = 0.0;
  for (int k = 0; k < burn_in + N; ++k) {
    truth = s.Phi * truth + s.G * correlatedNormal<3>(rng, Lu) + correlatedNormal<5>(rng, Lx);
    kf.step(s, truth + correlatedNormal<5>(rng, Lr), true);
    if (k >= burn_in) sum += kf.nis;
  }
  // THEN the mean NIS is chi2_5's mean 5, within 4 standard errors (var chi2_5 = 10)
  const double mean = sum / N;
  EXPECT_NEAR(mean, 5.0, 4.0 * std::sqrt(10.0 / N));
}

TEST(Kalman, NisDetectsUnderestimatedMeasurementNoise) {
  // GIVEN the same system but a filter that assumes R / 4 WHEN it runs THEN the mean NIS is clearly above 5
  const LinearSystem truth_sys = randomStableSystem(17);
  LinearSystem assumed = truth_sys;
  assumed.R /= 4.0;
  Rng rng(2025);
  const Mat5 Lx = truth_sys.Qx.llt().matrixL(), Lr = truth_sys.R.llt().matrixL();
  const Mat3 Lu = truth_sys.Qu.llt().matrixL();
  Vec5 truth = Vec5::Zero();
  CoreKalman kf{Vec5::Zero(), assumed.Qx};
  const int N = 5000;
  double sum = 0.0;
  for (int k = 0; k < N; ++k) {
    truth = truth_sys.Phi * truth + truth_sys.G * correlatedNormal<3>(rng, Lu) + correlatedNormal<5>(rng, Lx);
    kf.step(assumed, truth + correlatedNormal<5>(rng, Lr), true);
    sum += kf.nis;
  }
  EXPECT_GT(sum / N, 5.0 + 8.0 * std::sqrt(10.0 / N));
}

}  // namespace
}  // namespace fcs
