#include "fcs/core/dtibs_controller.hpp"

#include <Eigen/LU>

namespace fcs {
namespace {

Vec3 clampVec(const Vec3& v, const Vec3& limit, std::uint16_t& flags, int first_bit) {
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    out[i] = v[i] > limit[i] ? limit[i] : (v[i] < -limit[i] ? -limit[i] : v[i]);
    if (out[i] != v[i]) flags = static_cast<std::uint16_t>(flags | (1u << (first_bit + i)));
  }
  return out;
}

}  // namespace

DtibsController::DtibsController(const DtibsConfig& config, const AirframeConfig& nominal)
    : config_(config), model_(nominal), filter1_(config.filter1, config.Ts_s), filter2_(config.filter2, config.Ts_s) {}

const DtibsOutput& DtibsController::step(const DtibsInput& in) {
  const double Ts = config_.Ts_s;
  const Vec3& x1 = in.x1;
  const Vec3& x2 = in.x2;
  std::uint16_t flags = 0;

  if (!started_) {
    filter1_.reset(x1);
    filter2_.reset(x2);
    out_.zeta1.setZero();
    out_.zeta2.setZero();
  }

  // Step 1 — virtual rate command.
  filter1_.step(in.y_r);
  const Vec3& y_c = filter1_.value();
  const Vec3& ydot_c = filter1_.rate();
  const Vec3 z1 = x1 - y_c;
  const Mat3 g1Ts = AttitudeModel::g1(x1, in.known.theta_rad) * Ts;
  if (started_) {
    // Robust term update, paper Eq. 32 evaluated once z1(k) is known.
    const Vec3 residual1 = z1 - config_.c1 * z1_prev_ - g1Ts_prev_ * (x2 - x2c_raw_prev_);
    out_.zeta1 = clampVec(out_.zeta1 + config_.lambda1.cwiseProduct(residual1), config_.zeta1_limit_rad, flags, 3);
  }
  const Vec3 x1_dot = model_.f1(x1, in.known) + g1Ts * x2 / Ts;
  const Vec3 dx2d = g1Ts.partialPivLu().solve((config_.c1 - 1.0) * z1 - (x1_dot - ydot_c) * Ts - out_.zeta1);
  const Vec3 x2c_raw = x2 + dx2d;
  if (!started_) filter2_.reset(x2c_raw);
  filter2_.step(x2c_raw);
  const Vec3& x2c = filter2_.value();
  const Vec3& x2c_dot = filter2_.rate();

  // Step 2 — surface increment by time-delay control.
  const Vec3 z2 = x2 - x2c;
  const Vec3 x2_dot = started_ ? Vec3((x2 - x2_prev_) / Ts) : Vec3::Zero();
  if (started_) {
    const Vec3 residual2 = z2 - config_.c2 * z2_prev_ + g1Ts_prev_.transpose() * z1_prev_;
    out_.zeta2 = clampVec(out_.zeta2 + config_.lambda2.cwiseProduct(residual2), config_.zeta2_limit_radps, flags, 6);
  }
  const Vec3 du = ((config_.c2 - 1.0) * z2 - (x2_dot - x2c_dot) * Ts - g1Ts.transpose() * z1 - out_.zeta2)
                      .cwiseQuotient(config_.g2bar) / Ts;

  // u_d = u_m + du + Fil(u_d,prev - u_m)
  const Vec3 fil_in = started_ ? Vec3(u_d_prev_ - in.u_m) : Vec3::Zero();
  fil_state_ = started_ ? Vec3(fil_state_ + config_.fil_alpha * (fil_in - fil_state_)) : Vec3::Zero();
  const Vec3 u_d = clampVec(in.u_m + du + config_.fil_gain * fil_state_,
                            Vec3::Constant(config_.surface_limit_rad), flags, 0);

  z1_prev_ = z1;
  z2_prev_ = z2;
  x2_prev_ = x2;
  x2c_raw_prev_ = x2c_raw;
  g1Ts_prev_ = g1Ts;
  u_d_prev_ = u_d;
  started_ = true;

  out_.delta_cmd = u_d;
  out_.y_c = y_c;
  out_.ydot_c = ydot_c;
  out_.x2c = x2c;
  out_.x2c_dot = x2c_dot;
  out_.z1 = z1;
  out_.z2 = z2;
  out_.saturated = flags;
  return out_;
}

}  // namespace fcs
