#include "fcs/core/step_order.hpp"

#include <cmath>

namespace fcs {

StepArrival arrivalOf(std::int64_t step, std::int64_t last_computed, std::int64_t restart_steps) {
  if (last_computed < 0 || step < last_computed - restart_steps) return StepArrival::kFirst;
  if (step == last_computed + 1) return StepArrival::kNext;
  if (step > last_computed + 1) return StepArrival::kGap;
  return step == last_computed ? StepArrival::kComputed : StepArrival::kPassed;
}

std::int64_t stepsWithin(double span_s, double Ts_s) {
  return static_cast<std::int64_t>(std::ceil(span_s / Ts_s - 1e-9));
}

}  // namespace fcs
