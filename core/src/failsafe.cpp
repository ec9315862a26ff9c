#include "fcs/core/failsafe.hpp"

#include "fcs/core/closed_loop.hpp"

namespace fcs {

namespace {
constexpr double kNever = 1e300;
constexpr double kTimeEps = 1e-9;  // ages in lockstep are sums of sample periods
}  // namespace

const char* modeName(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::kNominal: return "nominal";
    case ControllerMode::kDegradedRaw: return "degraded (raw measurements)";
    case ControllerMode::kHoldTrim: return "hold trim";
    case ControllerMode::kDegradedSensor: return "degraded (sensor channel isolated)";
  }
  return "unknown";
}

const char* surfaceStateName(SurfaceState state) {
  switch (state) {
    case SurfaceState::kCommanded: return "commanded";
    case SurfaceState::kHolding: return "holding the last command";
    case SurfaceState::kRampingToTrim: return "ramping to trim";
  }
  return "unknown";
}

GuardedEkf::GuardedEkf(const EkfConfig& ekf, const AirframeConfig& nominal, const ValidationConfig& validation,
                       const FdiConfig& fdi)
    : ekf_(ekf, nominal),
      validation_(validation),
      fdi_(fdi, ekf.Ts_s, ekf.sigma_meas),
      fdi_on_(fdi.enabled && ekf.augment == EkfAugment::kBias),
      restart_steps_(stepsWithin(validation.max_age_s, ekf.Ts_s)),
      max_gap_steps_(stepsWithin(ekf.max_predict_s, ekf.Ts_s) + 1) {}

const EkfOutput& GuardedEkf::step(const SensorSample* m) {
  verdict_ = m ? checkSensor(*m, validation_) : Verdict{};
  arrival_ = m ? arrivalOf(m->step, k_, restart_steps_) : StepArrival::kNext;
  if (arrival_ == StepArrival::kComputed && k_measured_) arrival_ = StepArrival::kPassed;  // its step had one
  if (arrival_ == StepArrival::kPassed) {
    if (verdict_.ok()) verdict_ = {Rejection::kStepPassed, -1};
    return out_;  // the filter is past this step: nothing changes
  }
  const bool measured = m && verdict_.ok();
  if (arrival_ == StepArrival::kComputed) {
    if (measured) out_ = ekf_.correct(*m);  // the update of the step predicted without it; k_ stays
  } else {
    if (arrival_ == StepArrival::kGap)  // predict the lost steps (bounded: the filter gives up after max_predict_s)
      for (std::int64_t j = std::min(m->step - k_ - 1, max_gap_steps_); j > 0; --j) ekf_.predict();
    out_ = measured ? ekf_.step(*m) : ekf_.predict();
    k_ = m ? m->step : k_ + 1;
  }
  k_measured_ = measured;
  // The FDI judges the innovations of updates the filter made: a (re)start has none (its sigma is 0),
  // and a measurement the NIS gate rejected is the filter off the flight (a gap, a spike), not a channel
  // at fault; isolating on it froze channels on a stale estimate, which then diverged.
  if (fdi_on_ && measured && out_.updated && (out_.innovation_sd.array() > 0.0).all()) {
    const Vec5 z = out_.innovation.cwiseQuotient(out_.innovation_sd);
    const FdiOutput& f = fdi_.step(z, out_.x_hat, m->xF());
    ekf_.setIsolated(f.isolated);
  }
  out_.isolated = fdi_.output().isolated;
  out_.isolation_cause = fdi_.output().cause;
  return out_;
}

ControllerSupervisor::ControllerSupervisor(const DtibsConfig& controller, const AirframeConfig& nominal, bool ekf_in,
                                           const Vec3& trim_delta_rad, const ValidationConfig& validation,
                                           const FailsafeConfig& failsafe)
    : controller_(controller, nominal),
      ekf_in_(ekf_in),
      trim_(trim_delta_rad),
      validation_(validation),
      failsafe_(failsafe) {}

ControllerMode ControllerSupervisor::target(double now_s) {
  const bool measurement_good = measurement_.age(now_s) <= failsafe_.measurement_max_age_s + kTimeEps;
  const bool estimate_good =
      estimate_.value.valid && estimate_.age(now_s) <= failsafe_.estimate_max_age_s + kTimeEps;
  if (!measurement_good) measurement_good_since_s_ = kNever;
  else if (measurement_good_since_s_ == kNever) measurement_good_since_s_ = now_s;
  if (!estimate_good) estimate_good_since_s_ = kNever;
  else if (estimate_good_since_s_ == kNever) estimate_good_since_s_ = now_s;

  if (!measurement_good || !reference_.any) return ControllerMode::kHoldTrim;
  if (ekf_in_ && !estimate_good) return ControllerMode::kDegradedRaw;
  return ControllerMode::kNominal;  // kDegradedSensor is decided in step (it needs no recovery time of its own)
}

const SupervisorOutput& ControllerSupervisor::step(const SupervisorInput& in) {
  out_.rejected = 0;
  out_.mode_changed = false;
  const auto reject = [&](const Verdict& v, int input) {
    ++out_.rejected;
    out_.last_rejection = v;
    out_.last_rejected_input = input;
  };
  if (in.measurement) {
    const Verdict v = checkSensor(*in.measurement, validation_);
    if (v.ok()) measurement_ = {*in.measurement, in.now_s, true};
    else reject(v, 0);
  }
  if (in.estimate) {
    const Verdict v = checkEstimate(*in.estimate, in.estimate_t_s, validation_);
    if (v.ok()) estimate_ = {*in.estimate, in.now_s, true};
    else reject(v, 1);
  }
  if (in.reference) {
    const Verdict v = checkReference(*in.reference, in.reference_t_s, validation_);
    if (v.ok()) reference_ = {*in.reference, in.now_s, true};
    else reject(v, 2);
  }

  ControllerMode mode = target(in.now_s);
  // Down at once; up only after the inputs of the better mode were good for recover_s.
  if (started_ && mode < base_mode_) {
    const double since = mode == ControllerMode::kNominal && ekf_in_
                             ? std::max(estimate_good_since_s_, measurement_good_since_s_)
                             : measurement_good_since_s_;
    if (in.now_s - since + kTimeEps < failsafe_.recover_s) {
      mode = base_mode_ == ControllerMode::kHoldTrim && ekf_in_ && mode == ControllerMode::kNominal &&
                     in.now_s - measurement_good_since_s_ + kTimeEps >= failsafe_.recover_s
                 ? ControllerMode::kDegradedRaw
                 : base_mode_;
    }
  }
  base_mode_ = mode;
  // The EKF's estimate, one channel short: still the feed, reported as degraded (the FDI decides its return).
  out_.isolated = ekf_in_ ? estimate_.value.isolated : 0;
  out_.isolation_cause = ekf_in_ ? estimate_.value.isolation_cause : std::array<FdiTest, 5>{};
  if (mode == ControllerMode::kNominal && out_.isolated != 0) mode = ControllerMode::kDegradedSensor;
  out_.mode_changed = !started_ || mode != out_.mode;
  out_.mode = mode;
  started_ = true;
  out_.reference_stale = reference_.age(in.now_s) > failsafe_.reference_max_age_s + kTimeEps;

  if (mode == ControllerMode::kHoldTrim) {
    out_.delta_cmd = trim_;
    out_.control = nullptr;
  } else {
    const bool nominal_inputs = mode == ControllerMode::kNominal || mode == ControllerMode::kDegradedSensor;
    const ControllerFeed feed = nominal_inputs && ekf_in_ ? ControllerFeed::kEkf : ControllerFeed::kRaw;
    input_ = controllerInput(measurement_.value, estimate_.value, feed, reference_.value);
    const DtibsOutput& control = controller_.step(input_);
    out_.delta_cmd = control.delta_cmd;
    out_.control = &control;
  }
  return out_;
}

SurfaceFailsafe::SurfaceFailsafe(double Ts_s, const Vec3& trim_delta_rad, const ValidationConfig& validation,
                                   const FailsafeConfig& failsafe)
    : Ts_s_(Ts_s), trim_(trim_delta_rad), validation_(validation), failsafe_(failsafe) {
  out_.delta_cmd = trim_;
  out_.state = SurfaceState::kRampingToTrim;  // no command yet: the surfaces sit at trim
}

const SurfaceFailsafeOutput& SurfaceFailsafe::step(double now_s, const Vec3* command) {
  out_.rejection = command ? checkCommand(*command, validation_) : Verdict{};
  if (command && out_.rejection.ok()) command_ = {*command, now_s, true};
  const double age = command_.age(now_s);
  SurfaceState state = SurfaceState::kRampingToTrim;
  if (age <= failsafe_.command_max_age_s + kTimeEps) state = SurfaceState::kCommanded;
  else if (age <= failsafe_.command_max_age_s + failsafe_.hold_s + kTimeEps) state = SurfaceState::kHolding;
  if (state == SurfaceState::kRampingToTrim) {
    const double step = failsafe_.ramp_rate_radps * Ts_s_;
    out_.delta_cmd += (trim_ - out_.delta_cmd).cwiseMax(-step).cwiseMin(step);
  } else {
    out_.delta_cmd = command_.value;
  }
  out_.state_changed = state != out_.state;
  out_.state = state;
  return out_;
}

}  // namespace fcs
