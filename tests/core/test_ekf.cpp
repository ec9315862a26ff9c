// Ekf on x_F = [alpha beta p q r].
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "fcs/core/ekf.hpp"
#include "fcs/core/sensors.hpp"
#include "fcs/core/trim.hpp"

namespace fcs {
namespace {

// A plant that is exactly the EKF's model: nominal coefficients, no disturbance, no servo bias,
// trimmed at 22 m/s.
Plant nominalTrimmedPlant() {
  PlantConfig cfg;
  cfg.scale = AeroScale{};
  cfg.disturbance.d1_radps.setZero();
  cfg.actuator.bias_rad = 0.0;
  const TrimResult t = trimLevel(Airframe(cfg.airframe, cfg.scale), TrimCondition{22.0, 100.0});
  return Plant(cfg, trimPlantState(t, cfg.actuator), t.thrust_N);
}

Vec5 trueXF(const PlantTruth& t) {
  return (Vec5() << t.alpha_rad, t.beta_rad, t.x[rb::kP], t.x[rb::kQ], t.x[rb::kR]).finished();
}

// Worst symmetry defect (relative) and smallest eigenvalue seen over a run.
struct SpdMonitor {
  double worst_asymmetry = 0.0;
  double min_eigenvalue = 1e300;
  void check(const Eigen::MatrixXd& P) {
    worst_asymmetry = std::max(worst_asymmetry, (P - P.transpose()).cwiseAbs().maxCoeff() / P.cwiseAbs().maxCoeff());
    const Eigen::VectorXd eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (P + P.transpose())).eigenvalues();
    min_eigenvalue = std::min(min_eigenvalue, eig.minCoeff());
  }
};

// The spec's 5-state filter (EkfConfig::augment = kNone); the augmented one has
// tests of its own (test_bias_ekf.cpp) and shares the two at the end of this file.
EkfConfig specFilter() {
  EkfConfig c;
  c.augment = EkfAugment::kNone;
  return c;
}

SensorSample sampleWith(const Vec5& xF, double V, double phi, double theta, const Vec3& servo, double thrust) {
  SensorSample m;
  m.y.head<5>() = xF;
  m.y[ch::kPhi] = phi;
  m.y[ch::kTheta] = theta;
  m.y[ch::kV] = V;
  m.y.segment<3>(ch::kServoA) = servo;
  m.thrust_N = thrust;
  return m;
}

TEST(Ekf, FirstCallInitialisesWithMeasurementAndR) {
  // GIVEN a fresh EKF WHEN the first measurement arrives
  const EkfConfig cfg = specFilter();
  Ekf ekf(cfg, AirframeConfig{});
  EXPECT_FALSE(ekf.output().valid);
  const SensorSample m = sampleWith((Vec5() << 0.07, -0.02, 0.1, -0.05, 0.02).finished(), 22.0, 0.1, 0.07,
                                    Vec3(0.01, -0.08, 0.0), 30.0);
  const EkfOutput& out = ekf.step(m);
  // THEN x_hat = y, P = R = diag(sigma^2) and the output is valid
  EXPECT_TRUE(out.valid);
  EXPECT_EQ(out.x_hat, m.xF());
  const Mat5 R = cfg.sigma_meas.cwiseAbs2().asDiagonal();
  EXPECT_EQ(ekf.covariance(), R);
  EXPECT_EQ(out.P_diag, R.diagonal());
  EXPECT_EQ(out.innovation, Vec5::Zero());
  EXPECT_EQ(out.nis, 0.0);
}

TEST(Ekf, SecondCallPredictsWithPreviousSampleInputsThenUpdates) {
  // GIVEN two measurements with different known inputs and servo positions
  const EkfConfig cfg = specFilter();
  const AirframeConfig af;
  Ekf ekf(cfg, af);
  const SensorSample m0 = sampleWith((Vec5() << 0.07, -0.02, 0.1, -0.05, 0.02).finished(), 22.0, 0.1, 0.07,
                                     Vec3(0.02, -0.08, 0.01), 30.0);
  const SensorSample m1 = sampleWith((Vec5() << 0.071, -0.021, 0.12, -0.04, 0.025).finished(), 22.3, 0.12, 0.075,
                                     Vec3(0.03, -0.07, -0.02), 31.0);
  ekf.step(m0);
  // WHEN the second arrives
  const EkfOutput out = ekf.step(m1);
  // THEN it equals the spec's EKF written out: predict x_prior = x + Ts f(x, u) with sample 0's V, phi, theta,
  // T and servo positions; Phi = I + F Ts, G = [0; M_CA] Ts, P_prior = Phi P Phi' + G Qu G' + Qx with
  // P = R, Qx = 0.02 R, Qu = (0.3 deg)^2 I; then K = P_prior (P_prior + R)^-1, x = x_prior + K (y - x_prior)
  const double Ts = 0.005;
  const AttitudeModel model(af);
  const KnownInputs k0{22.0, 0.1, 0.07, 30.0};
  const Vec3 u0(0.02, -0.08, 0.01);
  const Vec5 x0 = m0.xF();
  const AttitudeModelJacobian jac = model.jacobian(x0, u0, k0);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(5, 5);
  for (int i = 0; i < 5; ++i) R(i, i) = std::pow(i < 2 ? deg2rad(2.0) : deg2rad(5.0), 2);
  const Eigen::MatrixXd Qx = 0.02 * R;
  const Eigen::MatrixXd Qu = Eigen::MatrixXd::Identity(3, 3) * std::pow(deg2rad(0.3), 2);
  const Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(5, 5) + Eigen::MatrixXd(jac.F) * Ts;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(5, 3);
  G.bottomRows(3) = Eigen::MatrixXd(jac.Gu).bottomRows(3) * Ts;
  const Eigen::VectorXd x_prior = x0 + Ts * model.f(x0, u0, k0);
  const Eigen::MatrixXd P_prior = Phi * R * Phi.transpose() + G * Qu * G.transpose() + Qx;
  const Eigen::MatrixXd S_inv = (P_prior + R).inverse();
  const Eigen::MatrixXd K = P_prior * S_inv;
  const Eigen::VectorXd nu = m1.xF() - x_prior;
  const Eigen::VectorXd x_post = x_prior + K * nu;
  const Eigen::MatrixXd P_post = (Eigen::MatrixXd::Identity(5, 5) - K) * P_prior;
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(out.x_hat[i], x_post[i], 1e-12) << "state " << i;
    EXPECT_NEAR(out.innovation[i], nu[i], 1e-12) << "state " << i;
    EXPECT_NEAR(out.P_diag[i], P_post(i, i), 1e-15) << "state " << i;
  }
  EXPECT_NEAR(out.nis, nu.dot(S_inv * nu), 1e-10);
  EXPECT_LT((ekf.covariance() - P_post).cwiseAbs().maxCoeff(), 1e-15);
  // (the prediction moved the state, so the check has teeth)
  EXPECT_GT((x_prior - x0).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(Ekf, PredictOnlyStepsAreEulerStepsOfTheModelAndGoingInvalidGrowsTheCovarianceByQx) {
  // GIVEN an EKF started off trim (f != 0) by one measurement, and an independently built nominal model
  const EkfConfig cfg = specFilter();
  const AirframeConfig af;
  Ekf ekf(cfg, af);
  const SensorSample m0 = sampleWith((Vec5() << 0.09, 0.03, 0.2, -0.1, 0.05).finished(), 21.5, 0.15, 0.06,
                                     Vec3(0.02, -0.09, 0.015), 29.0);
  ekf.step(m0);
  const AttitudeModel model(af);
  const KnownInputs k0{21.5, 0.15, 0.06, 29.0};
  const Vec3 u0(0.02, -0.09, 0.015);
  const double Ts = 0.005;
  const Eigen::MatrixXd R = Eigen::MatrixXd(cfg.sigma_meas.cwiseAbs2().asDiagonal());
  const Eigen::MatrixXd Qx = 0.02 * R;
  const Eigen::MatrixXd Qu = Eigen::MatrixXd::Identity(3, 3) * std::pow(deg2rad(0.3), 2);
  Vec5 x = m0.xF();
  Eigen::MatrixXd P = R;
  // WHEN it predicts without measurements for its whole horizon (max_predict_s = 0.05 s: 10 samples)
  for (int i = 0; i < 10; ++i) {
    const EkfOutput& out = ekf.predict();
    // THEN each step is x + Ts f(x, u) with the last sample's inputs and servo positions, and
    // P' = Phi P Phi' + G Qu G' + Qx with Phi = I + F Ts, G = [0; M_CA] Ts (no update in between)
    const AttitudeModelJacobian jac = model.jacobian(x, u0, k0);
    const Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(5, 5) + Eigen::MatrixXd(jac.F) * Ts;
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(5, 3);
    G.bottomRows(3) = Eigen::MatrixXd(jac.Gu).bottomRows(3) * Ts;
    const Vec5 step = Ts * model.f(x, u0, k0);
    x += step;
    P = Phi * P * Phi.transpose() + G * Qu * G.transpose() + Qx;
    ASSERT_TRUE(out.valid) << "step " << i;
    EXPECT_FALSE(out.updated);
    // (the step moves the state by far more than the tolerance: a 1 % error in Ts f is ~1e-6)
    ASSERT_GT(step.cwiseAbs().maxCoeff(), 1e-4) << "step " << i;
    for (int j = 0; j < 5; ++j) EXPECT_NEAR(out.x_hat[j], x[j], 1e-12) << "step " << i << " state " << j;
    EXPECT_LT((ekf.covariance() - P).cwiseAbs().maxCoeff(), 1e-15) << "step " << i;
  }
  // WHEN the horizon is over
  const Mat5 P_last = ekf.covariance();
  const EkfOutput& out = ekf.predict();
  // THEN the estimate is invalid and held, and the covariance grows by Qx to say so
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.x_hat, x);
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(ekf.covariance()(j, j) - P_last(j, j), Qx(j, j), 1e-15) << j;
  EXPECT_EQ(out.P_diag, ekf.covariance().diagonal());
  // and further samples without a measurement leave the given-up filter as it is
  const Mat5 P_invalid = ekf.covariance();
  EXPECT_FALSE(ekf.predict().valid);
  EXPECT_EQ(ekf.output().x_hat, x);
  EXPECT_EQ(ekf.covariance(), P_invalid);
}

class EitherFilter : public ::testing::TestWithParam<EkfAugment> {
 protected:
  EkfConfig config() const {
    EkfConfig c;
    c.augment = GetParam();
    return c;
  }
  /// The whole covariance the filter propagates (the augmented one: all its states).
  static Eigen::MatrixXd fullCovariance(const Ekf& ekf) {
    return ekf.config().augment == EkfAugment::kBias ? Eigen::MatrixXd(ekf.bias().covariance())
                                                     : Eigen::MatrixXd(ekf.covariance());
  }
};

TEST_P(EitherFilter, NoiseFreeTrimmedSteadyStateEstimateStaysAtTruth) {
  // GIVEN a trimmed plant identical to the EKF's nominal model, measured without noise or delay
  Plant plant = nominalTrimmedPlant();
  const Vec3 servo0 = plant.truth().servo_rad;
  Ekf ekf(config(), plant.config().airframe);
  double max_err = 0.0, max_nis = 0.0;
  SpdMonitor spd;
  // WHEN the EKF runs for 10 s
  for (int k = 0; k < 2000; ++k) {
    const EkfOutput& out = ekf.step(measureClean(plant.truth()));
    max_err = std::max(max_err, (out.x_hat - trueXF(plant.truth())).cwiseAbs().maxCoeff());
    max_nis = std::max(max_nis, out.nis);
    spd.check(fullCovariance(ekf));
    plant.step(servo0);
  }
  // THEN the estimate stays at the truth (the prediction has nothing to correct)
  EXPECT_LT(max_err, 1e-9);
  EXPECT_LT(max_nis, 1e-9);
  // and the covariance stays symmetric positive definite and settles below R
  EXPECT_LE(spd.worst_asymmetry, 1e-12);
  EXPECT_GT(spd.min_eigenvalue, 0.0);
  EXPECT_TRUE((ekf.output().P_diag.array() < EkfConfig{}.sigma_meas.cwiseAbs2().array()).all());
}

TEST_P(EitherFilter, CovarianceStaysSymmetricPositiveDefiniteUnderNoiseAndManoeuvre) {
  // GIVEN the default (uncertain, disturbed, biased) plant, noisy delayed measurements and manoeuvring
  // surfaces, for both covariance forms
  for (const bool joseph : {true, false}) {
    PlantConfig pc;
    const TrimResult t = trimLevel(Airframe(pc.airframe, pc.scale), TrimCondition{22.0, 100.0});
    Plant plant(pc, trimPlantState(t, pc.actuator), t.thrust_N);
    NoiseConfig nc;
    nc.switch_on_s = 0.0;
    NoiseInjector noise(nc);
    EkfConfig ec = config();
    ec.joseph_form = joseph;
    Ekf ekf(ec, pc.airframe);
    const Vec3 servo0 = plant.truth().servo_rad;
    SpdMonitor spd;
    bool finite = true;
    // WHEN the EKF runs for 4 s
    for (int k = 0; k < 800; ++k) {
      const EkfOutput& out = ekf.step(noise.step(measureClean(plant.truth())));
      spd.check(fullCovariance(ekf));
      finite = finite && out.x_hat.allFinite();
      const double s = std::sin(2.0 * kPi * 0.5 * plant.truth().t_s);
      plant.step(servo0 + Vec3(deg2rad(2.0) * s, deg2rad(1.0) * s, deg2rad(1.0) * s));
    }
    // THEN P is symmetric positive definite at every step
    EXPECT_LE(spd.worst_asymmetry, 1e-12) << (joseph ? "Joseph" : "simple");
    EXPECT_GT(spd.min_eigenvalue, 0.0) << (joseph ? "Joseph" : "simple");
    EXPECT_TRUE(finite);
  }
}

INSTANTIATE_TEST_SUITE_P(Ekf, EitherFilter, ::testing::Values(EkfAugment::kNone, EkfAugment::kBias),
                         [](const ::testing::TestParamInfo<EkfAugment>& i) {
                           return std::string(i.param == EkfAugment::kNone ? "Spec5State" : "BiasAugmented");
                         });

}  // namespace
}  // namespace fcs
