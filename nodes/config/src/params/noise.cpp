// noise.yaml: the sensor noise injector (fcs::NoiseConfig); its faults list is checked by the loader.
#include <stdexcept>
#include <string>

#include "declare.hpp"
#include "fcs/core/sensor_faults.hpp"
#include "fcs/core/sensors.hpp"

namespace fcs::config {

FileDecl noiseParams(const ClosedLoopConfig& d) {
  const NoiseConfig& n = d.noise;
  struct Channel {
    const char* key;
    const char* unit;
    double max;  ///< sigma in [0, max], bias in [-max, max]
    const char* what;
  };
  // Order of ch::Index.
  static const Channel kChannels[ch::kCount] = {
      {"alpha_deg", "deg", 90, "angle of attack"},
      {"beta_deg", "deg", 90, "sideslip"},
      {"p_degps", "deg/s", 1000, "roll rate"},
      {"q_degps", "deg/s", 1000, "pitch rate"},
      {"r_degps", "deg/s", 1000, "yaw rate"},
      {"phi_deg", "deg", 90, "roll angle"},
      {"theta_deg", "deg", 90, "pitch angle"},
      {"psi_deg", "deg", 90, "heading"},
      {"V_mps", "m/s", 50, "airspeed"},
      {"h_m", "m", 1000, "altitude"},
      {"servo_a_deg", "deg", 90, "aileron servo position u_m"},
      {"servo_e_deg", "deg", 90, "elevator servo position u_m"},
      {"servo_r_deg", "deg", 90, "rudder servo position u_m"},
  };
  // The file writes angles and rates in deg and deg/s, V and h in SI as the core does.
  const auto inFileUnit = [](int i, double v) { return i == ch::kV || i == ch::kH ? v : degrees(v); };
  std::vector<ParamDecl> params = {
      number("switch_on_s", "s", closed(0, 86400), n.switch_on_s,
             "noise and bias are applied from this sample time on (\"From t = 12 s\")")};
  for (int i = 0; i < ch::kCount; ++i)
    params.push_back(number(std::string("sigma.") + kChannels[i].key, kChannels[i].unit, closed(0, kChannels[i].max),
                            inFileUnit(i, n.sigma[i]),
                            std::string("standard deviation of the Gaussian noise on the ") + kChannels[i].what));
  for (int i = 0; i < ch::kCount; ++i)
    params.push_back(number(std::string("bias.") + kChannels[i].key, kChannels[i].unit,
                            closed(-kChannels[i].max, kChannels[i].max), inFileUnit(i, n.bias[i]),
                            std::string("mean bias on the ") + kChannels[i].what));
  params.push_back(integer("delay_samples", closed(0, NoiseInjector::kMaxDelay), n.delay_samples,
                           "every measurement reaches its consumer this many samples late (\"one sample late\"); "
                           "with a delay fault's delay_samples at most " + std::to_string(NoiseInjector::kMaxDelay)));
  // Any unsigned 64-bit integer: the decoder, not a range, bounds it.
  params.push_back(integer("seed", Range{0, kNoLimit, false, true}, static_cast<long long>(n.seed),
                           "RNG seed (unsigned 64-bit); the EKF-in and EKF-out runs see the same noise sequence"));
  // The core starts without faults; a default with some would need their YAML here.
  if (n.faults.count() != 0) throw std::logic_error("noise.yaml: the core's default NoiseConfig has faults");
  return {"noise",
          "sensor noise injector: every measurement delayed, then Gaussian noise and bias from switch_on_s, and "
          "sensor faults",
          std::move(params),
          {{"faults",
            "sensor faults, [] by default, at most " + std::to_string(FaultTable::kSlots) +
                "; each: kind (dropout, stuck, spike, delay, bias), channels, start_s, end_s and the kind's keys "
                "(see the comments of config/noise.yaml)",
            "[]",
            {"Fault modes (sensor_faults.hpp), none by default; switchable while running with fcs_fault.",
             "Each: kind (dropout | stuck | spike | delay | bias), channels (alpha beta p q r phi theta psi V h",
             "servo_a servo_e servo_r), start_s, end_s (.inf: to the end) of sample time, and per kind:",
             "  dropout: probability (a burst starts at a sample), burst_samples (samples lost per burst)",
             "  spike:   probability (per sample), magnitude (deg, deg/s, m/s or m; random sign)",
             "  bias:    magnitude (a step added from start_s)",
             "  delay:   delay_samples (added to delay_samples above; their sum at most " +
                 std::to_string(NoiseInjector::kMaxDelay) + ")",
             "  stuck:   nothing more (the channel keeps its value at start_s)",
             "A dropped channel reads NaN: consumers reject the whole sample and fall back.",
             "e.g. - {kind: dropout, channels: [alpha, beta, p, q, r], start_s: 20, end_s: 22, probability: 0.2, "
             "burst_samples: 5}"}}},
          {"Loaded into fcs::NoiseConfig (control-law.md \"Sensors and noise injector\")."},
          {
              {"sigma", {"Standard deviation per channel (the paper: alpha, beta 2 deg, p, q, r 5 deg/s; the rest",
                         "noise-free)."}},
              {"bias", {"Mean bias per channel (the paper: +0.2 deg, deg/s on alpha, beta, p, q, r)."}},
          }};
}

}  // namespace fcs::config
