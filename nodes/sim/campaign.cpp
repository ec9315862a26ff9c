#include "campaign.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <vector>

#include "fcs/config/load.hpp"
#include "fcs/core/random.hpp"

namespace fcs::sim {
namespace {

double draw(Rng& rng, const Interval& i) { return i.min + (i.max - i.min) * rng.uniform(); }

/// One {min: a, max: b} entry; the values are checked against [lo, hi].
Interval readInterval(const YAML::Node& root, const std::string& file, const std::string& key, double lo, double hi,
                      double scale) {
  const YAML::Node n = root[key];
  if (!n.IsDefined()) throw config::ConfigError(file, key, "missing required key");
  if (!n.IsMap() || n.size() != 2 || !n["min"].IsDefined() || !n["max"].IsDefined())
    throw config::ConfigError(file, key, "expected a map {min: number, max: number}");
  Interval out;
  for (const char* end : {"min", "max"}) {
    double v = 0.0;
    try {
      v = n[end].as<double>();
    } catch (const YAML::Exception&) {
      throw config::ConfigError(file, key + "." + end, "expected a number, got '" + n[end].Scalar() + "'");
    }
    if (!std::isfinite(v) || v < lo || v > hi)
      throw config::ConfigError(file, key + "." + end,
                                "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + n[end].Scalar());
    (std::string(end) == "min" ? out.min : out.max) = v * scale;
  }
  if (out.min > out.max) throw config::ConfigError(file, key, "min must not exceed max");
  return out;
}

}  // namespace

RunDraw drawRun(const CampaignConfig& c, std::uint64_t campaign_seed, std::uint64_t index) {
  // One generator per run, seeded from (campaign seed, index): the draw does not depend on the order runs execute in.
  Rng rng(campaign_seed * 0x9E3779B97F4A7C15ULL + index + 1);
  RunDraw d;
  d.noise_seed = rng.next();
  d.scale = {1 + draw(rng, c.uncertainty_F), 1 + draw(rng, c.uncertainty_F), 1 + draw(rng, c.uncertainty_F),
             1 + draw(rng, c.uncertainty_F), 1 + draw(rng, c.uncertainty_F), 1 + draw(rng, c.uncertainty_F)};
  d.actuator_bias_rad = draw(rng, c.actuator_bias_rad);
  for (int i = 0; i < 3; ++i) d.disturbance_radps[i] = draw(rng, c.disturbance_radps);
  d.trim_speed_mps = draw(rng, c.trim_speed_mps);
  return d;
}

ClosedLoopConfig applyDraw(ClosedLoopConfig base, const RunDraw& d) {
  base.noise.seed = d.noise_seed;
  base.plant.scale = d.scale;
  base.plant.actuator.bias_rad = d.actuator_bias_rad;
  base.plant.disturbance.d1_radps = d.disturbance_radps;
  base.scenario.trim.V_mps = d.trim_speed_mps;
  return base;
}

CampaignConfig loadCampaign(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw config::ConfigError(file, "", "cannot open file (missing or unreadable)");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw config::ConfigError(file, "", "YAML error: " + e.msg);
  }
  if (!root.IsMap()) throw config::ConfigError(file, "", "expected a map of ranges");
  const std::vector<std::string> keys{"uncertainty_F", "actuator_bias_deg", "disturbance_radps", "trim_speed_mps"};
  for (const auto& kv : root) {
    const std::string k = kv.first.Scalar();
    if (std::find(keys.begin(), keys.end(), k) == keys.end())
      throw config::ConfigError(file, k, "unknown key; allowed keys: uncertainty_F, actuator_bias_deg, disturbance_radps, trim_speed_mps");
  }
  CampaignConfig c;
  c.uncertainty_F = readInterval(root, file, "uncertainty_F", -0.9, 2.0, 1.0);
  c.actuator_bias_rad = readInterval(root, file, "actuator_bias_deg", -5.0, 5.0, 3.14159265358979323846 / 180.0);
  c.disturbance_radps = readInterval(root, file, "disturbance_radps", -1.0, 1.0, 1.0);
  c.trim_speed_mps = readInterval(root, file, "trim_speed_mps", 12.0, 40.0, 1.0);
  return c;
}

}  // namespace fcs::sim
