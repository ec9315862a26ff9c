#pragma once
// The textbook Kalman equations for a 5-state filter with H = I, separated
// from the aircraft model so they can be checked against a reference filter.
#include "fcs/core/types.hpp"

namespace fcs {

/// P_prior = Phi P Phi' + G Qu G' + Qx.
Mat5 propagateCovariance(const Mat5& P, const Mat5& Phi, const Mat53& G, const Mat3& Qu, const Mat5& Qx);

struct KalmanUpdate {
  Vec5 x;           ///< posterior state
  Mat5 P;           ///< posterior covariance
  Vec5 innovation;  ///< y - x_prior
  double nis;       ///< innovation' S^-1 innovation, S = P_prior + R
};

/// Measurement update with H = I: K = P_prior (P_prior + R)^-1, x = x_prior + K nu,
/// P = (I - K) P_prior (I - K)' + K R K' (Joseph) or (I - K) P_prior.
KalmanUpdate kalmanUpdate(const Vec5& x_prior, const Mat5& P_prior, const Vec5& y, const Mat5& R, bool joseph_form);

}  // namespace fcs
