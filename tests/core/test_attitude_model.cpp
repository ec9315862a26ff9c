// AttitudeModel: analytic Jacobian vs finite differences, and f vs the 6-DOF.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fcs/core/attitude_model.hpp"
#include "fcs/core/random.hpp"
#include "fcs/core/rigid_body.hpp"

namespace fcs {
namespace {

struct Condition {
  Vec5 xF;
  Vec3 u;
  KnownInputs k;
};

double uniformIn(Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }

// Random flight conditions with nonzero beta, rates and surfaces; every surface is kept at least
// 1 deg away from 0 so the |delta| drag terms are differentiable there.
std::vector<Condition> randomConditions(std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<Condition> out;
  for (int i = 0; i < n; ++i) {
    Condition c;
    c.xF << uniformIn(rng, -0.05, 0.25), uniformIn(rng, -0.2, 0.2), uniformIn(rng, -1.0, 1.0),
        uniformIn(rng, -1.0, 1.0), uniformIn(rng, -1.0, 1.0);
    if (std::abs(c.xF[xf::kBeta]) < 0.02) c.xF[xf::kBeta] = 0.05;
    for (int j = 0; j < 3; ++j) {
      const double mag = uniformIn(rng, deg2rad(1.0), deg2rad(20.0));
      c.u[j] = rng.uniform() < 0.5 ? -mag : mag;
    }
    c.k.V_mps = uniformIn(rng, 15.0, 32.0);
    c.k.phi_rad = uniformIn(rng, -0.6, 0.6);
    c.k.theta_rad = uniformIn(rng, -0.3, 0.4);
    c.k.thrust_N = uniformIn(rng, 0.0, 60.0);
    out.push_back(c);
  }
  return out;
}

AirframeConfig offsetReferencePoint() {
  AirframeConfig c;
  c.aero_ref_x_m = -0.04;  // reference point 4 cm aft of the CG: exercises the r_ref x F_B moment
  return c;
}

const AeroScale kNonUniformScale{1.3, 0.8, 1.15, 0.9, 1.25, 0.7};

// Central finite differences of f over z = [alpha beta p q r da de dr].
Eigen::Matrix<double, 5, 8> finiteDifferenceJacobian(const AttitudeModel& model, const Condition& c) {
  Eigen::Matrix<double, 5, 8> J;
  for (int j = 0; j < 8; ++j) {
    Vec5 xp = c.xF, xm = c.xF;
    Vec3 up = c.u, um = c.u;
    const double h = 1e-6;
    if (j < 5) {
      xp[j] += h;
      xm[j] -= h;
    } else {
      up[j - 5] += h;
      um[j - 5] -= h;
    }
    J.col(j) = (model.f(xp, up, c.k) - model.f(xm, um, c.k)) / (2.0 * h);
  }
  return J;
}

void expectJacobianMatchesFiniteDifferences(const AttitudeModel& model, std::uint64_t seed) {
  for (const Condition& c : randomConditions(seed, 8)) {
    const AttitudeModelJacobian jac = model.jacobian(c.xF, c.u, c.k);
    Eigen::Matrix<double, 5, 8> analytic;
    analytic << jac.F, jac.Gu;
    const Eigen::Matrix<double, 5, 8> fd = finiteDifferenceJacobian(model, c);
    // ~1e-6 relative: each entry against its own size, with the row's largest entry as the floor
    // (entries that are structurally tiny compared to their row are held to 1e-6 of that row).
    for (int i = 0; i < 5; ++i) {
      const double row_scale = fd.row(i).cwiseAbs().maxCoeff();
      for (int j = 0; j < 8; ++j) {
        const double tol = 1e-6 * std::max(std::abs(fd(i, j)), 1e-3 * row_scale) + 1e-9;
        EXPECT_NEAR(analytic(i, j), fd(i, j), tol) << "d f[" << i << "] / d z[" << j << "] at xF = "
                                                   << c.xF.transpose() << ", u = " << c.u.transpose();
      }
    }
  }
}

TEST(AttitudeModel, AnalyticJacobianMatchesFiniteDifferencesNominal) {
  // GIVEN the nominal reference airframe WHEN comparing the analytic Jacobian at random states
  // THEN it equals central finite differences of f
  expectJacobianMatchesFiniteDifferences(AttitudeModel(AirframeConfig{}), 11);
}

TEST(AttitudeModel, AnalyticJacobianMatchesFiniteDifferencesWithOffsetReferenceAndScale) {
  // GIVEN aero_ref_x_m != 0 and a non-uniform AeroScale (both add terms to the Jacobian)
  expectJacobianMatchesFiniteDifferences(AttitudeModel(offsetReferencePoint(), kNonUniformScale), 12);
}

// alpha_dot, beta_dot, p_dot, q_dot, r_dot from the 6-DOF at the same condition.
Vec5 sixDofAttitudeRates(const Airframe& airframe, const Condition& c) {
  Vec12 x = Vec12::Zero();
  x.segment<3>(rb::kU) = bodyVelocity(c.k.V_mps, c.xF[xf::kAlpha], c.xF[xf::kBeta]);
  x[rb::kPhi] = c.k.phi_rad;
  x[rb::kTheta] = c.k.theta_rad;
  x[rb::kPsi] = 0.7;  // heading does not matter
  x.segment<3>(rb::kP) = c.xF.tail<3>();
  const Vec12 dx = rigidBodyDerivative(airframe, x, c.u, c.k.thrust_N);
  const double u = x[rb::kU], v = x[rb::kV], w = x[rb::kW];
  const double ud = dx[rb::kU], vd = dx[rb::kV], wd = dx[rb::kW];
  const double V = c.k.V_mps, beta = c.xF[xf::kBeta];
  const double Vd = (u * ud + v * vd + w * wd) / V;
  Vec5 out;
  out[xf::kAlpha] = (u * wd - w * ud) / (u * u + w * w);
  out[xf::kBeta] = (V * vd - v * Vd) / (V * V * std::cos(beta));
  out.tail<3>() = dx.segment<3>(rb::kP);
  return out;
}

void expectModelAgreesWithSixDof(const AirframeConfig& cfg, const AeroScale& scale, std::uint64_t seed) {
  const AttitudeModel model(cfg, scale);
  const Airframe airframe(cfg, scale);
  for (const Condition& c : randomConditions(seed, 8)) {
    const Vec5 reduced = model.f(c.xF, c.u, c.k);
    const Vec5 full = sixDofAttitudeRates(airframe, c);
    for (int i = 0; i < 5; ++i)
      EXPECT_NEAR(reduced[i], full[i], 1e-10 * std::max(1.0, std::abs(full[i])))
          << "state " << i << " at xF = " << c.xF.transpose();
  }
}

TEST(AttitudeModel, ReducedModelAgreesWithSixDofNominal) {
  // GIVEN a 6-DOF state built from (V, alpha, beta, phi, theta, p, q, r)
  // WHEN converting the 6-DOF u_dot v_dot w_dot into alpha_dot, beta_dot
  // THEN the reduced model f gives the same alpha_dot beta_dot p_dot q_dot r_dot
  expectModelAgreesWithSixDof(AirframeConfig{}, AeroScale{}, 21);
}

TEST(AttitudeModel, ReducedModelAgreesWithSixDofWithOffsetReferenceAndScale) {
  expectModelAgreesWithSixDof(offsetReferencePoint(), kNonUniformScale, 22);
}

TEST(AttitudeModel, F1IsTheRateAndSurfaceFreePartOfF) {
  // GIVEN f1 (Assumption 1: no rate or surface terms) and g1
  // WHEN rates and surfaces are zero
  // THEN f1 + g1 x2 reproduces alpha_dot, beta_dot of f, and the phi row of f1 is zero
  const AttitudeModel model(AirframeConfig{});
  for (const Condition& c : randomConditions(31, 6)) {
    Vec5 xF = c.xF;
    xF.tail<3>().setZero();
    const Vec3 x1(c.k.phi_rad, xF[xf::kAlpha], xF[xf::kBeta]);
    const Vec3 f1 = model.f1(x1, c.k);
    const Vec5 f = model.f(xF, Vec3::Zero(), c.k);
    EXPECT_EQ(f1[att::kPhi], 0.0);
    EXPECT_NEAR(f1[att::kAlpha], f[xf::kAlpha], 1e-12);
    EXPECT_NEAR(f1[att::kBeta], f[xf::kBeta], 1e-12);
  }
}

TEST(AttitudeModel, G1MatchesEulerAndWindAxisKinematics) {
  // GIVEN phi, alpha, beta, theta WHEN building g1 THEN it is the spec's matrix:
  // [[1, sin(phi) tan(theta), cos(phi) tan(theta)], [-cos(alpha) tan(beta), 1, -sin(alpha) tan(beta)],
  //  [sin(alpha), 0, -cos(alpha)]]
  const double phi = 0.3, alpha = 0.1, beta = -0.07, theta = 0.2;
  const Mat3 G = AttitudeModel::g1(Vec3(phi, alpha, beta), theta);
  Mat3 expected;
  expected << 1.0, std::sin(phi) * std::tan(theta), std::cos(phi) * std::tan(theta),
      -std::cos(alpha) * std::tan(beta), 1.0, -std::sin(alpha) * std::tan(beta),
      std::sin(alpha), 0.0, -std::cos(alpha);
  EXPECT_LT((G - expected).cwiseAbs().maxCoeff(), 1e-15);
}

}  // namespace
}  // namespace fcs
