#pragma once
// Staleness failsafes (DESIGN "Reliability"; issue "fault tolerance" item 2),
// the same components in-process (ClosedLoop) and in the nodes. Time is the
// caller's: sample time in lockstep and in fcs_sim (so a fault run stays
// deterministic), the monotonic clock in realtime. A consumer hands each new
// sample with the time it came; a sample that fails validation is not used,
// and its input ages as if it had not come.
#include <cstdint>

#include "fcs/core/dtibs_controller.hpp"
#include "fcs/core/ekf.hpp"
#include "fcs/core/fdi.hpp"
#include "fcs/core/step_order.hpp"
#include "fcs/core/validation.hpp"

namespace fcs {

/// Ages and failsafe rates (config/failsafe.yaml).
struct FailsafeConfig {
  double measurement_max_age_s = 0.05;  ///< controller: older measurement -> hold trim
  double estimate_max_age_s = 0.025;    ///< controller (EKF in): older or invalid estimate -> raw measurements
  double reference_max_age_s = 0.05;    ///< controller: older reference -> the last one is held (and counted)
  double recover_s = 0.1;               ///< an input must be good this long before the controller returns to a better mode
  double command_max_age_s = 0.025;     ///< plant: older command -> hold the last one ...
  double hold_s = 0.2;                  ///< ... for this long, then ...
  double ramp_rate_radps = deg2rad(20); ///< ... ramp every surface to trim at this rate
  FdiConfig fdi;                        ///< fault detection and isolation in the EKF (fdi.hpp)
};

/// The controller's mode (msg::ControllerMode has the same order). kDegradedSensor:
/// nominal inputs, but the EKF has isolated a channel (EkfOutput::isolated names it);
/// it is last so the older modes keep their numbers, and ranks between nominal and raw.
enum class ControllerMode : std::uint8_t { kNominal = 0, kDegradedRaw, kHoldTrim, kDegradedSensor };
const char* modeName(ControllerMode mode);

/// One input of a consumer: the last accepted sample and when it came.
template <class T>
struct HeldInput {
  T value{};
  double received_s = 0.0;
  bool any = false;
  double age(double now_s) const { return any ? now_s - received_s : 1e300; }
};

/// The EKF behind its input check: a measurement that fails validation never
/// reaches the filter, which predicts instead. With the augmented filter the
/// FDI (fdi.hpp) watches every update's innovations; a channel it isolates is
/// left out of the filter's updates from the next sample until it returns.
/// The filter's state is that of one step (SensorSample::step), each period
/// predicted once (step_order.hpp): a measurement of the step predicted without it
/// (realtime: overdue) updates that prediction; an older one is dropped
/// (Rejection::kStepPassed); after lost steps the filter predicts through them.
class GuardedEkf {
 public:
  GuardedEkf(const EkfConfig& ekf, const AirframeConfig& nominal, const ValidationConfig& validation,
             const FdiConfig& fdi = FdiConfig{});

  /// measurement: the sample of this period, or null when none came (the next step predicted).
  const EkfOutput& step(const SensorSample* measurement);
  /// Why the last measurement was rejected (kNone: used or none came).
  const Verdict& lastVerdict() const { return verdict_; }
  /// Where the last measurement's step fell (kNext when none came).
  StepArrival lastArrival() const { return arrival_; }
  /// The step the estimate is of (-1 before the first).
  std::int64_t estimateStep() const { return k_; }
  const Ekf& ekf() const { return ekf_; }
  const ChannelFdi& fdi() const { return fdi_; }

 private:
  Ekf ekf_;
  ValidationConfig validation_;
  ChannelFdi fdi_;
  bool fdi_on_;
  Verdict verdict_;
  EkfOutput out_;
  std::int64_t restart_steps_;
  std::int64_t max_gap_steps_;  ///< beyond max_predict_s the filter is invalid and restarts on the measurement
  std::int64_t k_ = -1;
  bool k_measured_ = false;     ///< step k_ had its measurement (a second one for it is dropped)
  StepArrival arrival_ = StepArrival::kNext;
};


struct SupervisorInput {
  double now_s = 0.0;
  const SensorSample* measurement = nullptr;  ///< new this step, or null
  const EkfOutput* estimate = nullptr;        ///< new this step, or null
  double estimate_t_s = 0.0;                  ///< its sample time
  const Vec3* reference = nullptr;            ///< new this step, or null
  double reference_t_s = 0.0;
};

struct SupervisorOutput {
  ControllerMode mode = ControllerMode::kHoldTrim;
  bool mode_changed = false;
  Vec3 delta_cmd = Vec3::Zero();   ///< surface command (trim in hold)
  const DtibsOutput* control = nullptr;  ///< the controller's output when it ran (null in hold)
  bool reference_stale = false;    ///< the last reference is held beyond its max age
  int rejected = 0;                ///< inputs of this step that failed validation
  Verdict last_rejection;          ///< the last of them
  int last_rejected_input = -1;    ///< 0 measurement, 1 estimate, 2 reference
  /// EKF in: the isolated channels of the estimate held (EkfOutput::isolated); 0 with EKF out.
  std::uint8_t isolated = 0;
  std::array<FdiTest, 5> isolation_cause{};
};

/// The controller with its failsafe modes: nominal (the configured feed),
/// degraded (EKF in, but the estimate is stale or invalid: raw measurements),
/// hold trim (no usable measurement: the trim surfaces). It drops to a worse
/// mode at once and returns to a better one after recover_s of good inputs.
class ControllerSupervisor {
 public:
  ControllerSupervisor(const DtibsConfig& controller, const AirframeConfig& nominal, bool ekf_in,
                       const Vec3& trim_delta_rad, const ValidationConfig& validation,
                       const FailsafeConfig& failsafe);

  const SupervisorOutput& step(const SupervisorInput& in);
  const SupervisorOutput& output() const { return out_; }
  const DtibsController& controller() const { return controller_; }
  /// What the controller was given when it last ran.
  const DtibsInput& lastInput() const { return input_; }

 private:
  ControllerMode target(double now_s);

  DtibsController controller_;
  bool ekf_in_;
  Vec3 trim_;
  ValidationConfig validation_;
  FailsafeConfig failsafe_;
  HeldInput<SensorSample> measurement_;
  HeldInput<EkfOutput> estimate_;
  HeldInput<Vec3> reference_;
  double measurement_good_since_s_ = 1e300, estimate_good_since_s_ = 1e300;
  bool started_ = false;
  ControllerMode base_mode_ = ControllerMode::kHoldTrim;  ///< the mode before kDegradedSensor is applied
  DtibsInput input_;
  SupervisorOutput out_;
};

enum class SurfaceState : std::uint8_t { kCommanded = 0, kHolding, kRampingToTrim };
const char* surfaceStateName(SurfaceState state);

struct SurfaceFailsafeOutput {
  Vec3 delta_cmd = Vec3::Zero();
  SurfaceState state = SurfaceState::kCommanded;
  bool state_changed = false;
  Verdict rejection;  ///< why this step's command was rejected (kNone: none or used)
};

/// The actuator side: a fresh, valid command passes; a stale one is held for
/// hold_s, then every surface ramps to trim at ramp_rate_radps.
class SurfaceFailsafe {
 public:
  SurfaceFailsafe(double Ts_s, const Vec3& trim_delta_rad, const ValidationConfig& validation,
                   const FailsafeConfig& failsafe);

  /// command: new this step, or null.
  const SurfaceFailsafeOutput& step(double now_s, const Vec3* command);
  const SurfaceFailsafeOutput& output() const { return out_; }

 private:
  double Ts_s_;
  Vec3 trim_;
  ValidationConfig validation_;
  FailsafeConfig failsafe_;
  HeldInput<Vec3> command_;
  SurfaceFailsafeOutput out_;
};

}  // namespace fcs
