#pragma once
// Where a sample's step index falls against the last step its consumer computed.
// In realtime a consumer's watchdog computes a step whose input is overdue, on the
// held or predicted input; that input may still come after it, or never. A step is
// computed once: an incremental controller stepped twice for one period doubles its
// increment (a surface kick), and a filter that predicts a period twice runs ahead of
// the plant. In lockstep and in-process every sample is kNext.
#include <cstdint>

namespace fcs {

enum class StepArrival : std::uint8_t {
  kFirst,     ///< nothing computed yet, or a step so far behind that its source restarted
  kNext,      ///< the step after the last computed: the normal case
  kGap,       ///< later than the next: the samples between were lost
  kComputed,  ///< the step last computed, which went without it
  kPassed,    ///< older than the step last computed
};

/// last_computed: -1 before the first step. restart_steps: a sample more than this
/// many steps behind is a restarted source's (stepsWithin(max_age_s, Ts): a sample that
/// old by its step, yet not by its stamp, cannot be the same source's).
StepArrival arrivalOf(std::int64_t step, std::int64_t last_computed, std::int64_t restart_steps);

/// The steps within a span (rounded up): the restart threshold for arrivalOf.
std::int64_t stepsWithin(double span_s, double Ts_s);

}  // namespace fcs
