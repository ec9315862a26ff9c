#include "fcs/core/kalman.hpp"

#include <Eigen/Cholesky>

namespace fcs {

Mat5 propagateCovariance(const Mat5& P, const Mat5& Phi, const Mat53& G, const Mat3& Qu, const Mat5& Qx) {
  return Phi * P * Phi.transpose() + G * Qu * G.transpose() + Qx;
}

KalmanUpdate kalmanUpdate(const Vec5& x_prior, const Mat5& P_prior, const Vec5& y, const Mat5& R, bool joseph_form) {
  const Eigen::LLT<Mat5> S_llt(P_prior + R);
  KalmanUpdate u;
  u.innovation = y - x_prior;
  const Mat5 K = S_llt.solve(P_prior).transpose();  // P S^-1, both symmetric
  u.x = x_prior + K * u.innovation;
  const Mat5 I_K = Mat5::Identity() - K;
  u.P = joseph_form ? Mat5(I_K * P_prior * I_K.transpose() + K * R * K.transpose()) : Mat5(I_K * P_prior);
  u.nis = u.innovation.dot(S_llt.solve(u.innovation));
  return u;
}

}  // namespace fcs
