#include "fcs/core/bias_ekf.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace fcs {
namespace {

double wrapPi(double a) { return std::remainder(a, 2.0 * kPi); }

/// The measured channels alpha .. psi and h (V is a known input, not measured here).
VecBm measured(const SensorSample& m) {
  VecBm y;
  y << m.y.head<8>(), m.y[ch::kH];
  return y;
}

}  // namespace

BiasEkf::BiasEkf(const EkfConfig& c, const AirframeConfig& nominal) : config_(c), model_(nominal), H_(BiasModel::H()) {
  const Vec5 R5 = c.sigma_meas.cwiseAbs2();
  const double ra = c.sigma_attitude_rad * c.sigma_attitude_rad, rh = c.sigma_h_m * c.sigma_h_m;
  VecBm r;
  r << R5, ra, ra, ra, rh;
  R_ = r.asDiagonal();
  // Q: x_F as the 5-state filter (a factor of R); the kinematic states by their
  // Euler-step error; the model-error and bias states as random walks.
  const double Ts = c.Ts_s;
  const double wa = c.model_error_walk_radps * c.model_error_walk_radps * Ts;
  const double ww = c.model_error_walk_radps2 * c.model_error_walk_radps2 * Ts;
  const double wb = c.bias_walk * c.bias_walk * Ts;
  VecB q;
  q << c.bias_qx_factor * R5, ra, ra, ra, rh, wa, wa, ww, ww, ww, wa, wb, wb, wb, wb;
  Q_ = q.asDiagonal();
  // A start knows x_F and the kinematic channels to their R; model error and
  // biases start at zero with what one minute of their walk (or bias_sigma0) allows.
  const double b0 = c.bias_sigma0 * c.bias_sigma0;
  VecB p0;
  p0 << r, 60.0 * wa / Ts, 60.0 * wa / Ts, 60.0 * ww / Ts, 60.0 * ww / Ts, 60.0 * ww / Ts, 60.0 * wa / Ts, b0, b0, b0,
      b0;
  P0_ = p0.asDiagonal();
  Qu_ = Mat3::Identity() * c.qu_sigma_rad * c.qu_sigma_rad;
}

void BiasEkf::initialise(const SensorSample& m) {
  // An isolated channel's reading is not to be believed: its state keeps the last estimate (0 at the first start).
  const VecB before = x_;
  x_.setZero();
  x_.head<bx::kMeas>() = measured(m);
  for (int i = 0; i < 5; ++i)
    if (isolated_ >> i & 1u) x_[i] = before[i];
  P_ = P0_;
  out_.innovation.setZero();
  out_.innovation_sd.setZero();
  out_.nis = 0.0;
  out_.valid = true;
  outliers_in_row_ = 0;
}

void BiasEkf::propagate() {
  const double Ts = config_.Ts_s;
  const KnownInputs k{prev_.V(), prev_.euler()[0], prev_.euler()[1], prev_.thrust_N};
  const Vec3 u = prev_.servo();
  const BiasModelJacobian jac = model_.jacobian(x_, u, k);
  const MatB Phi = MatB::Identity() + jac.F * Ts;
  const MatB3 G = jac.Gu * Ts;
  x_ += Ts * model_.f(x_, u, k);
  P_ = Phi * P_ * Phi.transpose() + G * Qu_ * G.transpose() + Q_;
}

const EkfOutput& BiasEkf::step(const SensorSample& meas) { return measure(meas, true); }

const EkfOutput& BiasEkf::correct(const SensorSample& meas) { return measure(meas, false); }

const EkfOutput& BiasEkf::measure(const SensorSample& meas, bool propagate_first) {
  out_.updated = true;
  out_.outlier = false;
  if (!out_.valid || outliers_in_row_ >= config_.nis_reset_after) {
    initialise(meas);
  } else {
    if (propagate_first) propagate();
    VecBm nu = measured(meas) - H_ * x_;
    nu[bx::kPsi] = wrapPi(nu[bx::kPsi]);  // heading is an angle: the innovation is the short way round
    out_.innovation = nu.head<5>();
    for (int i = 0; i < 5; ++i)
      out_.innovation_sd[i] = std::sqrt((H_.row(i) * P_ * H_.row(i).transpose()).value() + R_(i, i));
    // An isolated channel: no H row, no innovation; S keeps its R on the diagonal, so K has no column for it.
    MatBmB H = H_;
    for (int i = 0; i < 5; ++i) {
      if (!(isolated_ >> i & 1u)) continue;
      H.row(i).setZero();
      nu[i] = 0.0;
    }
    const Eigen::Matrix<double, bx::kCount, bx::kMeas> PHt = P_ * H.transpose();
    const MatBm S = H * PHt + R_;
    const Eigen::LLT<MatBm> S_llt(S);
    // The gate judges the noisy channels alone (chi2 with 5 dof, as the 5-state
    // filter's): the noise-free channels' pseudo-noise is no sensor statistics.
    const Mat5 S5 = S.topLeftCorner<5, 5>();
    const Vec5 nu5 = nu.head<5>();
    out_.nis = nu5.dot(Eigen::LLT<Mat5>(S5).solve(nu5));
    if (out_.nis > config_.nis_gate) {  // an outlier: keep the prediction
      out_.updated = false;
      out_.outlier = true;
      ++out_.outliers;
      ++outliers_in_row_;
    } else {
      const Eigen::Matrix<double, bx::kCount, bx::kMeas> K = S_llt.solve(PHt.transpose()).transpose();
      x_ += K * nu;
      const MatB I_KH = MatB::Identity() - K * H;
      P_ = config_.joseph_form ? MatB(I_KH * P_ * I_KH.transpose() + K * R_ * K.transpose()) : MatB(I_KH * P_);
      outliers_in_row_ = 0;
    }
  }
  // (correct: predict() counted this period already)
  out_.since_update_s = out_.updated ? 0.0 : out_.since_update_s + (propagate_first ? config_.Ts_s : 0.0);
  prev_ = meas;
  publish();
  return out_;
}

const EkfOutput& BiasEkf::predict() {
  out_.updated = false;
  out_.outlier = false;
  if (!out_.valid) return out_;
  out_.since_update_s += config_.Ts_s;
  if (out_.since_update_s <= config_.max_predict_s + 1e-9) {
    propagate();
  } else {
    out_.valid = false;  // x held; the covariance keeps growing to say so
    P_ += Q_;
  }
  publish();
  return out_;
}

void BiasEkf::publish() {
  out_.x_hat = x_.head<5>();
  out_.P_diag = P_.diagonal().head<5>();
  out_.bias_hat << x_[bx::kBAlpha], x_[bx::kBBeta], 0.0, x_[bx::kBQ], x_[bx::kBR];
  out_.model_error_hat = x_.segment<5>(bx::kDAlpha);
  out_.phi_model_error_hat_radps = x_[bx::kDPhi];
}

}  // namespace fcs
