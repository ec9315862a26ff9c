// Ekf on x_F = [alpha beta p q r].
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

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

void expectSymmetricPositiveDefinite(const Mat5& P, int k) {
  EXPECT_LE((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-12 * P.cwiseAbs().maxCoeff()) << "step " << k;
  const Vec5 eig = Eigen::SelfAdjointEigenSolver<Mat5>(0.5 * (P + P.transpose())).eigenvalues();
  EXPECT_GT(eig.minCoeff(), 0.0) << "step " << k;
}

TEST(Ekf, FirstCallInitialisesWithMeasurementAndR) {
  // GIVEN a fresh EKF WHEN the first measurement arrives
  const EkfConfig cfg;
  Ekf ekf(cfg, AirframeConfig{});
  EXPECT_FALSE(ekf.output().valid);
  SensorSample m;
  m.y.head<5>() << 0.07, -0.02, 0.1, -0.05, 0.02;
  m.y[ch::kV] = 22.0;
  m.y[ch::kTheta] = 0.07;
  m.thrust_N = 30.0;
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

TEST(Ekf, NoiseFreeTrimmedSteadyStateEstimateStaysAtTruth) {
  // GIVEN a trimmed plant identical to the EKF's nominal model, measured without noise or delay
  Plant plant = nominalTrimmedPlant();
  const Vec3 servo0 = plant.truth().servo_rad;
  Ekf ekf(EkfConfig{}, plant.config().airframe);
  double max_err = 0.0, max_nis = 0.0;
  // WHEN the EKF runs for 10 s
  for (int k = 0; k < 2000; ++k) {
    const SensorSample m = measureClean(plant.truth());
    const EkfOutput& out = ekf.step(m);
    const Vec5 truth(plant.truth().alpha_rad, plant.truth().beta_rad, plant.truth().x[rb::kP],
                     plant.truth().x[rb::kQ], plant.truth().x[rb::kR]);
    max_err = std::max(max_err, (out.x_hat - truth).cwiseAbs().maxCoeff());
    max_nis = std::max(max_nis, out.nis);
    expectSymmetricPositiveDefinite(ekf.covariance(), k);
    plant.step(servo0);
  }
  // THEN the estimate stays at the truth (the prediction has nothing to correct)
  EXPECT_LT(max_err, 1e-9);
  EXPECT_LT(max_nis, 1e-9);
  // and the covariance settles below R
  EXPECT_TRUE((ekf.output().P_diag.array() < EkfConfig{}.sigma_meas.cwiseAbs2().array()).all());
}

TEST(Ekf, CovarianceStaysSymmetricPositiveDefiniteUnderNoiseAndManoeuvre) {
  // GIVEN the default (uncertain, disturbed, biased) plant, noisy delayed measurements and manoeuvring
  // surfaces, for both covariance forms
  for (const bool joseph : {true, false}) {
    PlantConfig pc;
    const TrimResult t = trimLevel(Airframe(pc.airframe, pc.scale), TrimCondition{22.0, 100.0});
    Plant plant(pc, trimPlantState(t, pc.actuator), t.thrust_N);
    NoiseConfig nc;
    nc.switch_on_s = 0.0;
    NoiseInjector noise(nc);
    EkfConfig ec;
    ec.joseph_form = joseph;
    Ekf ekf(ec, pc.airframe);
    const Vec3 servo0 = plant.truth().servo_rad;
    // WHEN the EKF runs for 4 s
    for (int k = 0; k < 800; ++k) {
      const EkfOutput& out = ekf.step(noise.step(measureClean(plant.truth())));
      // THEN P is symmetric positive definite at every step
      expectSymmetricPositiveDefinite(ekf.covariance(), k);
      EXPECT_TRUE(out.x_hat.allFinite());
      const double s = std::sin(2.0 * kPi * 0.5 * plant.truth().t_s);
      plant.step(servo0 + Vec3(deg2rad(2.0) * s, deg2rad(1.0) * s, deg2rad(1.0) * s));
    }
  }
}

}  // namespace
}  // namespace fcs
