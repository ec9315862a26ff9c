#pragma once
// Configuration and output of the EKF (ekf.hpp), shared by the 5-state filter and
// the augmented one (bias_ekf.hpp).
#include <array>
#include <cstdint>

#include "fcs/core/fdi.hpp"
#include "fcs/core/types.hpp"

namespace fcs {

/// none: the spec's 5-state filter. bias: the filter augmented with model-error
/// and sensor-bias states and the noise-free channels as measurements (issue 15).
enum class EkfAugment { kNone, kBias };

struct EkfConfig {
  double Ts_s = 0.005;
  /// Measurement noise sigma per state: R = diag(sigma^2). Spec: 2 deg, 2 deg, 5 deg/s x3.
  Vec5 sigma_meas = (Vec5() << deg2rad(2), deg2rad(2), deg2rad(5), deg2rad(5), deg2rad(5)).finished();
  double qx_factor = 0.02;               ///< Qx = qx_factor * R
  double qu_sigma_rad = deg2rad(0.3);    ///< Qu = qu_sigma^2 I (servo position uncertainty)
  bool joseph_form = true;               ///< covariance update in Joseph form
  /// Chi-square gate on the NIS (5 degrees of freedom): a measurement above it is an
  /// outlier, not used (predict only) and counted. 30 ~ P(chi2_5 > 30) = 1.5e-5.
  double nis_gate = 30.0;
  /// After this many outliers in a row the filter, not the sensor, is taken to be
  /// wrong: it restarts from the measurement (x = y, P = R).
  int nis_reset_after = 20;
  /// Without a measurement the filter predicts for this long, then holds x and
  /// reports invalid; the next measurement restarts it.
  double max_predict_s = 0.05;

  // augment = kBias (bias_ekf.hpp; docs/estimation.md "The augmented model").
  EkfAugment augment = EkfAugment::kBias;  ///< default by the measurements (docs/estimation.md)
  /// Qx of x_F in the augmented filter = bias_qx_factor * R: the model-error
  /// states carry the plant-model mismatch, so x_F needs less process noise.
  double bias_qx_factor = 0.001;
  /// Pseudo-measurement sigma of the noise-free phi theta psi (rad) and h (m):
  /// the Euler-step error of their kinematics over Ts, not sensor noise.
  double sigma_attitude_rad = deg2rad(0.005);
  double sigma_h_m = 1e-4;
  /// Random-walk intensity of the model-error states: alpha beta phi (rad/s per
  /// sqrt(s)) and p q r (rad/s^2 per sqrt(s)); Q = walk^2 Ts.
  double model_error_walk_radps = deg2rad(0.5);
  double model_error_walk_radps2 = deg2rad(10.0);
  /// Random-walk intensity of the bias states (rad or rad/s per sqrt(s)) and their initial sigma.
  double bias_walk = deg2rad(0.05);
  double bias_sigma0 = deg2rad(0.5);
};

struct EkfOutput {
  Vec5 x_hat = Vec5::Zero();       ///< [alpha beta p q r] (rad, rad/s)
  Vec5 P_diag = Vec5::Zero();      ///< diagonal of the posterior covariance
  Vec5 innovation = Vec5::Zero();  ///< y - x_hat_prior
  double nis = 0.0;                ///< innovation' S^-1 innovation
  bool valid = false;              ///< false until the first measurement, and after max_predict_s without one
  bool updated = false;            ///< this output used a measurement (false: predicted only)
  bool outlier = false;            ///< this measurement failed the NIS gate
  std::uint64_t outliers = 0;      ///< measurements rejected by the NIS gate so far
  double since_update_s = 0.0;     ///< time since the last measurement update
  /// augment = kBias: sensor-bias estimates of alpha beta p q r (p: not a state, 0)
  /// and model-error estimates of their dynamics; zero otherwise.
  Vec5 bias_hat = Vec5::Zero();
  Vec5 model_error_hat = Vec5::Zero();
  double phi_model_error_hat_radps = 0.0;  ///< model error of the phi kinematics (reads d1 minus the p bias)
  /// augment = kBias: sqrt of the innovation covariance S_ii of alpha beta p q r (from the
  /// prediction, with every channel: what the FDI normalises by); 0 at a (re)start and otherwise.
  Vec5 innovation_sd = Vec5::Zero();
  /// The FDI (fdi.hpp, GuardedEkf): bit i: channel i of x_F left out of the updates, and why.
  std::uint8_t isolated = 0;
  std::array<FdiTest, 5> isolation_cause{};
};

}  // namespace fcs
