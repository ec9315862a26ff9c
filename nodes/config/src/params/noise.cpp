// noise.yaml: the sensor noise injector (fcs::NoiseConfig); its faults list is checked by the loader.
#include <string>

#include "declare.hpp"
#include "fcs/core/sensor_faults.hpp"
#include "fcs/core/sensors.hpp"

namespace fcs::config {

FileDecl noiseParams() {
  struct Channel {
    const char* key;
    const char* unit;
    double max;  ///< sigma in [0, max], bias in [-max, max]
    const char* what;
    const char* sigma;  ///< defaults, as the shipped file writes them
    const char* bias;
  };
  // Order of ch::Index: the paper's noise is on alpha, beta, p, q, r only.
  static const Channel kChannels[ch::kCount] = {
      {"alpha_deg", "deg", 90, "angle of attack", "2.0", "0.2"},
      {"beta_deg", "deg", 90, "sideslip", "2.0", "0.2"},
      {"p_degps", "deg/s", 1000, "roll rate", "5.0", "0.2"},
      {"q_degps", "deg/s", 1000, "pitch rate", "5.0", "0.2"},
      {"r_degps", "deg/s", 1000, "yaw rate", "5.0", "0.2"},
      {"phi_deg", "deg", 90, "roll angle", "0.0", "0.0"},
      {"theta_deg", "deg", 90, "pitch angle", "0.0", "0.0"},
      {"psi_deg", "deg", 90, "heading", "0.0", "0.0"},
      {"V_mps", "m/s", 50, "airspeed", "0.0", "0.0"},
      {"h_m", "m", 1000, "altitude", "0.0", "0.0"},
      {"servo_a_deg", "deg", 90, "aileron servo position u_m", "0.0", "0.0"},
      {"servo_e_deg", "deg", 90, "elevator servo position u_m", "0.0", "0.0"},
      {"servo_r_deg", "deg", 90, "rudder servo position u_m", "0.0", "0.0"},
  };
  std::vector<ParamDecl> params = {
      number("switch_on_s", "s", closed(0, 86400), "12.0", "noise and bias are applied from this sample time on")};
  for (const Channel& c : kChannels)
    params.push_back(number(std::string("sigma.") + c.key, c.unit, closed(0, c.max), c.sigma,
                            std::string("standard deviation of the Gaussian noise on the ") + c.what));
  for (const Channel& c : kChannels)
    params.push_back(number(std::string("bias.") + c.key, c.unit, closed(-c.max, c.max), c.bias,
                            std::string("mean bias on the ") + c.what));
  params.push_back(integer("delay_samples", closed(0, NoiseInjector::kMaxDelay), "1",
                           "every measurement reaches its consumer this many samples late; with a delay fault's "
                           "delay_samples at most " + std::to_string(NoiseInjector::kMaxDelay)));
  // Any unsigned 64-bit integer: the decoder, not a range, bounds it.
  params.push_back(integer("seed", Range{0, kNoLimit, false, true}, "1",
                           "RNG seed (unsigned 64-bit); the EKF-in and EKF-out runs see the same noise sequence"));
  return {"noise",
          "sensor noise injector: every measurement delayed, then Gaussian noise and bias from switch_on_s, and "
          "sensor faults",
          std::move(params),
          {{"faults",
            "sensor faults, [] by default, at most " + std::to_string(FaultTable::kSlots) +
                "; each: kind (dropout, stuck, spike, delay, bias), channels, start_s, end_s and the kind's keys "
                "(see the comments of config/noise.yaml)"}}};
}

}  // namespace fcs::config
