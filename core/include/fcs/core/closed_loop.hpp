#pragma once
// In-process wiring of the components, in the order the node set runs them:
// plant truth(k) -> sensors -> noise (delay) -> EKF -> reference -> controller
// -> plant step k -> k+1. The reference result and what fcs_sim runs. Every
// consumer validates its inputs and falls back as the nodes do (failsafe.hpp),
// on sample time: a fault run in fcs_sim is the lockstep node set's run.
#include "fcs/core/dtibs_controller.hpp"
#include "fcs/core/ekf.hpp"
#include "fcs/core/failsafe.hpp"
#include "fcs/core/plant.hpp"
#include "fcs/core/scenario.hpp"
#include "fcs/core/sensors.hpp"

namespace fcs {

/// Which state feeds the controller: the EKF estimate ("EKF in") or the raw
/// measurement ("EKF out"; the EKF then only runs for monitoring).
enum class ControllerFeed { kEkf, kRaw };

struct ClosedLoopConfig {
  PlantConfig plant;   ///< plant.airframe is also the nominal model of EKF and controller
  NoiseConfig noise;
  EkfConfig ekf;
  DtibsConfig controller;
  ScenarioConfig scenario = paperScenario();
  ControllerFeed feed = ControllerFeed::kEkf;
  ValidationConfig validation;
  FailsafeConfig failsafe;
};

/// Everything that happened at one sample k.
struct ClosedLoopSample {
  PlantTruth truth;          ///< state at t_k
  SensorSample clean;        ///< clean sensor reading of truth (noise-injector input)
  SensorSample measured;     ///< what the consumers received at k
  EkfOutput estimate;
  Vec3 y_r = Vec3::Zero();
  DtibsInput controller_input;
  DtibsOutput control;       ///< the controller's last output (not stepped in hold trim)
  ControllerMode mode = ControllerMode::kNominal;
  std::uint8_t isolated = 0;  ///< the controller's view of the FDI: isolated channels of the estimate it held
  std::array<FdiTest, 5> isolation_cause{};
  Vec3 delta_cmd = Vec3::Zero();   ///< the controller's command (trim in hold trim)
  SurfaceState surfaces = SurfaceState::kCommanded;
  Vec3 delta_applied = Vec3::Zero();  ///< what the servos were given, held over [t_k, t_k+1)
  int rejected = 0;          ///< samples rejected by validation at k (every consumer)
};

/// Samples in a run: duration / sample period.
std::int64_t scenarioSteps(const ClosedLoopConfig& config);

/// Controller input from a measurement and, for "EKF in", the estimate.
DtibsInput controllerInput(const SensorSample& measured, const EkfOutput& estimate, ControllerFeed feed,
                           const Vec3& y_r);

/// The trim of the actual plant (its airframe scaled by the uncertainty) at the
/// scenario's condition, where ClosedLoop starts its plant; throws when it does not converge.
TrimResult trimActualPlant(const PlantConfig& plant, const TrimCondition& condition);

/// The surfaces the controller holds in hold-trim mode: the trim of the nominal
/// airframe (the controller does not know the actual one).
Vec3 nominalTrimSurfaces(const ClosedLoopConfig& config);

class ClosedLoop {
 public:
  explicit ClosedLoop(const ClosedLoopConfig& config);

  /// Runs sample k and advances the plant to k+1. Allocates nothing.
  const ClosedLoopSample& step();
  std::int64_t steps() const { return k_; }
  std::int64_t totalSteps() const;
  bool done() const { return k_ >= totalSteps(); }
  const TrimResult& trim() const { return trim_; }
  const ClosedLoopConfig& config() const { return config_; }

  /// The components in their current state (copy one to replay it on recorded inputs).
  const Plant& plant() const { return plant_; }
  const NoiseInjector& noise() const { return noise_; }
  const Ekf& ekf() const { return ekf_.ekf(); }
  const ChannelFdi& fdi() const { return ekf_.fdi(); }
  const DtibsController& controller() const { return controller_.controller(); }
  /// Faults switched while running (as the noise node's control topic does).
  NoiseInjector& noise() { return noise_; }

 private:
  ClosedLoopConfig config_;
  TrimResult trim_;
  Plant plant_;
  NoiseInjector noise_;
  GuardedEkf ekf_;
  ControllerSupervisor controller_;
  SurfaceFailsafe surfaces_;
  std::int64_t k_ = 0;
  ClosedLoopSample sample_;
};

}  // namespace fcs
