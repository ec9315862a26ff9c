#pragma once
// Monte Carlo campaigns of fcs_sim: what varies from run to run, and how one
// run's configuration is drawn. Pure functions of (base config, ranges, seed,
// run index): run i of a campaign is the same whatever --jobs is.
#include <cstdint>
#include <string>

#include "fcs/core/closed_loop.hpp"

namespace fcs::sim {

/// A closed interval; each run draws uniformly in it (min == max: fixed).
struct Interval {
  double min = 0.0, max = 0.0;
};

/// config/montecarlo.yaml: the ranges a campaign samples.
struct CampaignConfig {
  Interval uncertainty_F{-0.3, 0.3};      ///< per coefficient group (CL CD CY Cl Cm Cn), drawn independently
  Interval actuator_bias_rad{-deg2rad(0.5), deg2rad(0.5)};  ///< surface bias (all three surfaces)
  Interval disturbance_radps{0.0, 0.05};  ///< d1 on phi, alpha, beta dot, each drawn independently, rad/s
  Interval trim_speed_mps{19.0, 25.0};    ///< trim airspeed of the scenario
};

/// What run `index` of a campaign flies.
struct RunDraw {
  std::uint64_t noise_seed = 1;
  AeroScale scale;
  double actuator_bias_rad = 0.0;
  Vec3 disturbance_radps = Vec3::Zero();
  double trim_speed_mps = 22.0;
};

RunDraw drawRun(const CampaignConfig& campaign, std::uint64_t campaign_seed, std::uint64_t index);

/// The base configuration with the draw applied.
ClosedLoopConfig applyDraw(ClosedLoopConfig base, const RunDraw& draw);

/// Loads and checks config/montecarlo.yaml (every key required, min <= max, ranges physical).
CampaignConfig loadCampaign(const std::string& file);

}  // namespace fcs::sim
