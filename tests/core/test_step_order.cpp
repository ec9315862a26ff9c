// A step is computed once (step_order.hpp): where a sample's step falls against
// the consumer's last, and the EKF behind its guard taking late, lost, repeated
// and restarted measurements the way the realtime node set delivers them.
#include <gtest/gtest.h>

#include <vector>

#include "fcs/core/closed_loop.hpp"
#include "fcs/core/failsafe.hpp"
#include "fcs/core/step_order.hpp"

namespace fcs {
namespace {

TEST(StepOrder, NamesWhereASampleFallsAgainstTheLastStepComputed) {
  const std::int64_t restart = 100;
  EXPECT_EQ(arrivalOf(0, -1, restart), StepArrival::kFirst);
  EXPECT_EQ(arrivalOf(7, -1, restart), StepArrival::kFirst);
  EXPECT_EQ(arrivalOf(11, 10, restart), StepArrival::kNext);
  EXPECT_EQ(arrivalOf(13, 10, restart), StepArrival::kGap);
  EXPECT_EQ(arrivalOf(10, 10, restart), StepArrival::kComputed);
  EXPECT_EQ(arrivalOf(9, 10, restart), StepArrival::kPassed);
  EXPECT_EQ(arrivalOf(1000 - restart, 1000, restart), StepArrival::kPassed);
  EXPECT_EQ(arrivalOf(1000 - restart - 1, 1000, restart), StepArrival::kFirst);  // the source restarted
  EXPECT_EQ(arrivalOf(0, 5000, restart), StepArrival::kFirst);
}

TEST(StepOrder, CountsTheStepsWithinASpanRoundingUp) {
  EXPECT_EQ(stepsWithin(0.5, 0.005), 100);
  EXPECT_EQ(stepsWithin(0.05, 0.005), 10);
  EXPECT_EQ(stepsWithin(0.051, 0.005), 11);
}

/// The paper flight's measurements (noise from 12 s), the EKF's input in fcs_sim.
std::vector<SensorSample> paperMeasurements(std::int64_t steps) {
  ClosedLoop loop{ClosedLoopConfig{}};
  std::vector<SensorSample> out;
  for (std::int64_t k = 0; k < steps; ++k) out.push_back(loop.step().measured);
  return out;
}

GuardedEkf paperEkf() {
  const ClosedLoopConfig c;
  return GuardedEkf(c.ekf, c.plant.airframe, c.validation, c.failsafe.fdi);
}

TEST(GuardedEkfSteps, AMeasurementThatComesAfterItsStepWasPredictedGivesTheEstimateOfOneOnTime) {
  // GIVEN the paper flight's measurements, WHEN every 50th comes after the EKF node's watchdog
  // predicted its step (realtime: overdue by half a period), THEN the late one updates that
  // prediction: the estimate is the on-time filter's, bit for bit, and the period is predicted once.
  const std::vector<SensorSample> y = paperMeasurements(4000);
  GuardedEkf on_time = paperEkf(), late = paperEkf();
  int late_ones = 0;
  for (const SensorSample& m : y) {
    const EkfOutput& a = on_time.step(&m);
    if (m.step % 50 == 49) {
      const EkfOutput& predicted = late.step(nullptr);
      EXPECT_FALSE(predicted.updated);
      EXPECT_EQ(late.estimateStep(), m.step);
      late.step(&m);
      EXPECT_EQ(late.lastArrival(), StepArrival::kComputed);
      EXPECT_TRUE(late.lastVerdict().ok());
      ++late_ones;
    } else {
      late.step(&m);
    }
    const EkfOutput& b = late.ekf().output();
    ASSERT_EQ(b.x_hat, a.x_hat) << "step " << m.step;
    ASSERT_EQ(b.P_diag, a.P_diag) << "step " << m.step;
    ASSERT_EQ(b.updated, a.updated) << "step " << m.step;
    ASSERT_EQ(late.fdi().output().isolated, on_time.fdi().output().isolated) << "step " << m.step;
    ASSERT_EQ(late.estimateStep(), on_time.estimateStep());
  }
  EXPECT_EQ(late_ones, 80);
}

TEST(GuardedEkfSteps, AMeasurementOlderThanTheStepComputedIsDroppedAndSaysWhy) {
  // GIVEN a filter whose watchdog predicted two steps, WHEN the first of them comes late,
  // THEN it changes nothing and is rejected as kStepPassed; the second still updates.
  const std::vector<SensorSample> y = paperMeasurements(600);
  GuardedEkf ekf = paperEkf();
  for (int k = 0; k < 500; ++k) ekf.step(&y[k]);
  ekf.step(nullptr);
  ekf.step(nullptr);
  const EkfOutput before = ekf.ekf().output();
  ekf.step(&y[500]);
  EXPECT_EQ(ekf.lastArrival(), StepArrival::kPassed);
  EXPECT_EQ(ekf.lastVerdict().why, Rejection::kStepPassed);
  EXPECT_EQ(ekf.ekf().output().x_hat, before.x_hat);
  EXPECT_EQ(ekf.estimateStep(), 501);
  const EkfOutput& e = ekf.step(&y[501]);
  EXPECT_EQ(ekf.lastArrival(), StepArrival::kComputed);
  EXPECT_TRUE(e.updated);
  // a second measurement for a step that had one (another writer's, a repeat) is dropped too
  ekf.step(&y[501]);
  EXPECT_EQ(ekf.lastArrival(), StepArrival::kPassed);
  EXPECT_EQ(ekf.lastVerdict().why, Rejection::kStepPassed);
}

TEST(GuardedEkfSteps, LostMeasurementsArePredictedThroughAsTheWatchdogWouldHave) {
  // GIVEN two filters, WHEN one is handed nulls for steps 701-703 and the other never hears of
  // them (the samples were lost and its watchdog did not fire), THEN both estimate step 704 alike.
  const std::vector<SensorSample> y = paperMeasurements(800);
  GuardedEkf watched = paperEkf(), gap = paperEkf();
  for (std::int64_t k = 0; k < 800; ++k) {
    const bool lost = k >= 701 && k <= 703;
    watched.step(lost ? nullptr : &y[k]);
    if (!lost) gap.step(&y[k]);
    if (k == 704) {
      EXPECT_EQ(gap.lastArrival(), StepArrival::kGap);
    }
    if (!lost) {
      ASSERT_EQ(gap.ekf().output().x_hat, watched.ekf().output().x_hat) << "step " << k;
    }
  }
}

TEST(GuardedEkfSteps, ARestartedSourceIsTakenUpFromItsFirstStep) {
  // GIVEN a filter at step 3000, WHEN its source restarts at step 0 (a respawned plant),
  // THEN the sample is used, not dropped as old, and the filter follows the new steps.
  const std::vector<SensorSample> y = paperMeasurements(3001);
  GuardedEkf ekf = paperEkf();
  for (const SensorSample& m : y) ekf.step(&m);
  const EkfOutput& e = ekf.step(&y[0]);
  EXPECT_EQ(ekf.lastArrival(), StepArrival::kFirst);
  EXPECT_TRUE(ekf.lastVerdict().ok());
  EXPECT_EQ(ekf.estimateStep(), 0);
  EXPECT_TRUE(e.valid);
  ekf.step(&y[1]);
  EXPECT_EQ(ekf.lastArrival(), StepArrival::kNext);
}

}  // namespace
}  // namespace fcs
