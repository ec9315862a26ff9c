// DtibsController: hand computation of two samples from control-law.md, and boundedness.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "fcs/core/dtibs_controller.hpp"

namespace fcs {
namespace {

// ---- The spec's equations, written out independently of the controller ----

// g1(x1, theta) = [[1, sin(phi) tan(theta), cos(phi) tan(theta)], [-cos(alpha) tan(beta), 1, -sin(alpha) tan(beta)],
//                  [sin(alpha), 0, -cos(alpha)]]
Mat3 handG1(const Vec3& x1, double theta) {
  const double phi = x1[0], alpha = x1[1], beta = x1[2];
  Mat3 G;
  G(0, 0) = 1.0;
  G(0, 1) = std::sin(phi) * std::tan(theta);
  G(0, 2) = std::cos(phi) * std::tan(theta);
  G(1, 0) = -std::cos(alpha) * std::tan(beta);
  G(1, 1) = 1.0;
  G(1, 2) = -std::sin(alpha) * std::tan(beta);
  G(2, 0) = std::sin(alpha);
  G(2, 1) = 0.0;
  G(2, 2) = -std::cos(alpha);
  return G;
}

// The paper's f1 (nominal): phi row 0 (all of phi_dot is g1 x2); alpha and beta rows from the wind-axis
// force equations with gravity, thrust, lift CL0 + CLa alpha and side force CYb beta (Assumption 1).
Vec3 handF1(const AirframeConfig& a, const Vec3& x1, const KnownInputs& k) {
  const double phi = x1[0], alpha = x1[1], beta = x1[2];
  const double V = k.V_mps, T = k.thrust_N, th = k.theta_rad, m = a.mass_kg, g = a.g_mps2;
  const double qbarS = 0.5 * a.rho_kgm3 * V * V * a.S_m2;
  const double lift = qbarS * (a.aero.CL0 + a.aero.CLa * alpha);
  const double side = qbarS * (a.aero.CYb * beta);
  // components along the wind axes z_w = (-sin a, 0, cos a) and y_w = (-cos a sin b, cos b, -sin a sin b)
  const Vec3 grav_B(-std::sin(th), std::sin(phi) * std::cos(th), std::cos(phi) * std::cos(th));
  const Vec3 zw(-std::sin(alpha), 0.0, std::cos(alpha));
  const Vec3 yw(-std::cos(alpha) * std::sin(beta), std::cos(beta), -std::sin(alpha) * std::sin(beta));
  const Vec3 thrust_B(T, 0.0, 0.0);
  const double Fz = -lift + thrust_B.dot(zw) + m * g * grav_B.dot(zw);
  const double Fy = side + thrust_B.dot(yw) + m * g * grav_B.dot(yw);
  return {0.0, Fz / (m * V * std::cos(beta)), Fy / (m * V)};
}

Vec3 clampTo(const Vec3& v, const Vec3& lim) { return v.cwiseMax(-lim).cwiseMin(lim); }

// One DTIBS sample by hand. The two command filters are black boxes (CommandFilter); their start is the
// controller's documented reading (the spec does not fix it): filter 1 at rest at the first x1, filter 2 at
// rest at its first input; x2_dot = 0 on the first sample (no x2(k-1) yet); robust terms start at 0.
struct HandDtibs {
  DtibsConfig cfg;
  AirframeConfig af;
  CommandFilter f1, f2;
  bool started = false;
  Vec3 zeta1 = Vec3::Zero(), zeta2 = Vec3::Zero();
  Vec3 z1_prev, z2_prev, x2_prev, x2c_raw_prev;
  Mat3 g1Ts_prev;

  HandDtibs(const DtibsConfig& c, const AirframeConfig& a)
      : cfg(c), af(a), f1(c.filter1, c.Ts_s), f2(c.filter2, c.Ts_s) {}

  Vec3 step(const DtibsInput& in) {
    const double Ts = cfg.Ts_s;
    if (!started) f1.reset(in.x1);
    // Step 1.1: filter 1
    f1.step(in.y_r);
    const Vec3 y_c = f1.value(), ydot_c = f1.rate();
    // 1.2
    const Vec3 z1 = in.x1 - y_c;
    const Mat3 g1Ts = handG1(in.x1, in.known.theta_rad) * Ts;
    // 1.3: zeta1 <- zeta1 + lambda1 [z1(k) - c1 z1(k-1) - (g1 Ts)(k-1) (x2(k) - x2c_raw(k-1))]; the g1 Ts is
    // the one that produced x2c_raw(k-1)
    if (started) {
      Vec3 r1 = z1 - cfg.c1 * z1_prev - g1Ts_prev * (in.x2 - x2c_raw_prev);
      zeta1 = clampTo(zeta1 + cfg.lambda1.asDiagonal() * r1, cfg.zeta1_limit_rad);
    }
    // 1.4
    const Vec3 x1_dot = handF1(af, in.x1, in.known) + handG1(in.x1, in.known.theta_rad) * in.x2;
    // 1.5
    const Vec3 dx2d = g1Ts.inverse() * ((cfg.c1 - 1.0) * z1 - (x1_dot - ydot_c) * Ts - zeta1);
    // 1.6
    const Vec3 x2c_raw = in.x2 + dx2d;
    if (!started) f2.reset(x2c_raw);
    f2.step(x2c_raw);
    const Vec3 x2c = f2.value(), x2c_dot = f2.rate();
    // 2.1
    const Vec3 z2 = in.x2 - x2c;
    // 2.2
    const Vec3 x2_dot = started ? Vec3((in.x2 - x2_prev) / Ts) : Vec3::Zero();
    // 2.3: zeta2 <- zeta2 + lambda2 [z2(k) - c2 z2(k-1) + (g1 Ts)(k-1)' z1(k-1)]
    if (started) {
      Vec3 r2 = z2 - cfg.c2 * z2_prev + g1Ts_prev.transpose() * z1_prev;
      zeta2 = clampTo(zeta2 + cfg.lambda2.asDiagonal() * r2, cfg.zeta2_limit_radps);
    }
    // 2.4
    const Mat3 g2bar_inv = Vec3(1.0 / cfg.g2bar[0], 1.0 / cfg.g2bar[1], 1.0 / cfg.g2bar[2]).asDiagonal();
    const Vec3 du = g2bar_inv * ((cfg.c2 - 1.0) * z2 - (x2_dot - x2c_dot) * Ts - g1Ts.transpose() * z1 - zeta2) / Ts;
    // 2.5 with Fil gain 0
    const Vec3 u_d = clampTo(in.u_m + du, Vec3::Constant(cfg.surface_limit_rad));

    z1_prev = z1;
    z2_prev = z2;
    x2_prev = in.x2;
    x2c_raw_prev = x2c_raw;
    g1Ts_prev = g1Ts;
    started = true;
    return u_d;
  }
};

DtibsInput firstInput() {
  DtibsInput in;
  in.x1 = Vec3(deg2rad(3.0), deg2rad(4.0), deg2rad(1.0));
  in.x2 = Vec3(0.05, -0.02, 0.01);
  in.u_m = Vec3(deg2rad(0.5), deg2rad(-2.0), deg2rad(0.2));
  in.y_r = Vec3(deg2rad(20.0), deg2rad(5.0), 0.0);
  in.known = {22.0, in.x1[0], deg2rad(4.5), 35.0};
  return in;
}

DtibsInput secondInput() {
  DtibsInput in = firstInput();
  in.x1 += Vec3(deg2rad(0.02), deg2rad(-0.01), deg2rad(0.005));
  in.x2 += Vec3(0.01, 0.004, -0.003);
  in.u_m += Vec3(deg2rad(0.1), deg2rad(-0.05), deg2rad(0.02));
  in.known.phi_rad = in.x1[0];
  in.known.theta_rad += deg2rad(0.01);
  in.known.V_mps = 22.01;
  return in;
}

TEST(DtibsController, FirstAndSecondCommandMatchHandComputation) {
  // GIVEN the default configuration and nominal airframe, and two consecutive inputs
  const DtibsConfig cfg;
  const AirframeConfig af;
  DtibsController ctrl(cfg, af);
  HandDtibs hand(cfg, af);
  // WHEN the controller runs two samples
  const DtibsOutput out1 = ctrl.step(firstInput());
  const Vec3 expected1 = hand.step(firstInput());
  const Vec3 zeta1_after_1 = hand.zeta1;
  const DtibsOutput out2 = ctrl.step(secondInput());
  const Vec3 expected2 = hand.step(secondInput());
  // THEN delta_cmd equals the hand computation from control-law.md to 1e-12
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out1.delta_cmd[i], expected1[i], 1e-12) << "first call, surface " << i;
    EXPECT_NEAR(out2.delta_cmd[i], expected2[i], 1e-12) << "second call, surface " << i;
  }
  // and the case exercises the unsaturated path with nonzero increments and robust terms
  EXPECT_EQ(out1.saturated, 0);
  EXPECT_EQ(out2.saturated, 0);
  EXPECT_EQ(zeta1_after_1, Vec3::Zero());
  EXPECT_GT(hand.zeta1.cwiseAbs().minCoeff(), 0.0);
  EXPECT_GT(hand.zeta2.cwiseAbs().minCoeff(), 0.0);
  EXPECT_GT((out1.delta_cmd - firstInput().u_m).cwiseAbs().minCoeff(), 1e-4);
  EXPECT_LT((out2.zeta1 - hand.zeta1).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((out2.zeta2 - hand.zeta2).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(DtibsController, RobustTermsStayBoundedUnderPersistentTrackingError) {
  // GIVEN a "plant" that never responds: every sample the same attitude, far from the reference, and the
  // same large body rates that never move that attitude (a large, persistent unmodelled term in both steps)
  const DtibsConfig cfg;
  DtibsController ctrl(cfg, AirframeConfig{});
  DtibsInput in;
  in.x1 = Vec3(0.0, deg2rad(2.0), 0.0);
  in.x2 = Vec3(3.0, 3.0, -3.0);
  in.u_m = Vec3::Zero();
  in.y_r = Vec3(deg2rad(45.0), deg2rad(12.0), deg2rad(8.0));
  in.known = {22.0, 0.0, deg2rad(2.0), 35.0};
  std::uint16_t seen = 0;
  double worst_zeta1 = 0.0, worst_zeta2 = 0.0, worst_surface = 0.0;  // |value| / bound
  int bad_flags = 0, first_bad_flag_step = -1;
  // WHEN the controller runs for 500 s (lambda2 for r is only 0.01 Ts per sample, so zeta2_r winds slowly)
  for (int k = 0; k < 100000; ++k) {
    const DtibsOutput& out = ctrl.step(in);
    for (int i = 0; i < 3; ++i) {
      worst_zeta1 = std::max(worst_zeta1, std::abs(out.zeta1[i]) / cfg.zeta1_limit_rad[i]);
      worst_zeta2 = std::max(worst_zeta2, std::abs(out.zeta2[i]) / cfg.zeta2_limit_radps[i]);
      worst_surface = std::max(worst_surface, std::abs(out.delta_cmd[i]) / cfg.surface_limit_rad);
      // a set flag bit means the quantity sits at its bound
      const bool ok = (!(out.saturated & (1u << (3 + i))) || std::abs(out.zeta1[i]) == cfg.zeta1_limit_rad[i]) &&
                      (!(out.saturated & (1u << (6 + i))) || std::abs(out.zeta2[i]) == cfg.zeta2_limit_radps[i]) &&
                      (!(out.saturated & (1u << i)) || std::abs(out.delta_cmd[i]) == cfg.surface_limit_rad);
      if (!ok && bad_flags++ == 0) first_bad_flag_step = k;
    }
    if (!out.delta_cmd.allFinite() || !out.zeta1.allFinite() || !out.zeta2.allFinite()) {
      ADD_FAILURE() << "non-finite output at k = " << k;
      break;
    }
    seen = static_cast<std::uint16_t>(seen | out.saturated);
  }
  // THEN the robust terms never exceeded their bounds and the command never exceeded the surface limit
  EXPECT_LE(worst_zeta1, 1.0);
  EXPECT_LE(worst_zeta2, 1.0);
  EXPECT_LE(worst_surface, 1.0);
  EXPECT_EQ(bad_flags, 0) << "first at k = " << first_bad_flag_step;
  // and the clamps were hit, and flagged, on every channel of both robust terms, and still are at the end
  EXPECT_EQ(seen & 0x1F8u, 0x1F8u) << "flags seen: 0x" << std::hex << seen;
  EXPECT_EQ(ctrl.output().saturated & 0x1F8u, 0x1F8u) << "flags at the end: 0x" << std::hex << ctrl.output().saturated;
  EXPECT_EQ(ctrl.output().zeta1.cwiseAbs(), cfg.zeta1_limit_rad);
  EXPECT_EQ(ctrl.output().zeta2.cwiseAbs(), cfg.zeta2_limit_radps);
}

TEST(DtibsController, Zeta1IsLeakyAndSettlesOnUnmodelledRateWithoutClamping) {
  // GIVEN a frozen attitude with zero rates (the model predicts x1_dot = f1, the "plant" shows none)
  // WHEN run long enough THEN zeta1 settles at -f1 Ts (Eq. 32's residual contains -zeta1): it does not wind up
  const DtibsConfig cfg;
  DtibsController ctrl(cfg, AirframeConfig{});
  DtibsInput in;
  in.x1 = Vec3(0.0, deg2rad(2.0), 0.0);
  in.y_r = Vec3(deg2rad(45.0), deg2rad(12.0), deg2rad(8.0));
  in.known = {22.0, 0.0, deg2rad(2.0), 35.0};
  for (int k = 0; k < 20000; ++k) ctrl.step(in);
  const Vec3 f1 = AttitudeModel(AirframeConfig{}).f1(in.x1, in.known);
  EXPECT_LT((ctrl.output().zeta1 + f1 * cfg.Ts_s).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(ctrl.output().saturated & 0x38u, 0u);
}

TEST(DtibsController, SurfaceCommandSaturatesAndIsFlagged) {
  // GIVEN servos already near the stops and a large error WHEN the controller runs
  const DtibsConfig cfg;
  DtibsController ctrl(cfg, AirframeConfig{});
  DtibsInput in;
  in.x1 = Vec3(0.0, deg2rad(2.0), 0.0);
  in.x2 = Vec3(2.0, 2.0, -2.0);
  in.u_m = Vec3::Constant(deg2rad(24.0));
  in.y_r = Vec3(deg2rad(-45.0), deg2rad(2.0), 0.0);
  in.known = {22.0, 0.0, deg2rad(2.0), 35.0};
  std::uint16_t seen = 0;
  for (int k = 0; k < 200; ++k) {
    const DtibsOutput& out = ctrl.step(in);
    // THEN the command stays within +-25 deg and a saturated surface is flagged
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(out.delta_cmd[i]), cfg.surface_limit_rad);
      const bool at_limit = std::abs(out.delta_cmd[i]) == cfg.surface_limit_rad;
      EXPECT_EQ(at_limit, (out.saturated & (1u << i)) != 0) << "k = " << k << ", surface " << i;
    }
    seen = static_cast<std::uint16_t>(seen | out.saturated);
  }
  EXPECT_NE(seen & 0x7u, 0u);
}

}  // namespace
}  // namespace fcs
