#pragma once
// Discrete-time incremental backstepping attitude controller (spec: "DTIBS
// controller"; paper Sec. 3.2). Step 1 is INDI-type and gives a virtual rate
// command; step 2 is TDC-type and gives the surface increment without g2.
#include <cstdint>

#include "fcs/core/attitude_model.hpp"
#include "fcs/core/command_filter.hpp"

namespace fcs {

struct DtibsConfig {
  double Ts_s = 0.005;
  double c1 = 0.98;  ///< step-1 error contraction per sample (k = (1 - c)/Ts = 4/s)
  double c2 = 0.98;  ///< step-2 error contraction per sample
  Vec3 lambda1 = Vec3::Constant(0.005);                     ///< robust-term gain, per sample (paper Eq. 32)
  Vec3 lambda2 = Vec3(10.0, 20.0, 0.01) * 0.005;            ///< diag(10, 20, 0.01) Ts, per sample
  Vec3 g2bar = Vec3(60.0, -30.0, -30.0);                    ///< TDC gain (rad/s^2 per rad), this airframe's signs
  /// Filter 1 on y_r = [phi alpha beta]: wn 8, zeta 1, |.| <= (60, 15, 10) deg, rate <= (60, 30, 30) deg/s
  /// (spec), and |accel| <= 240 deg/s^2 (ours, not the paper's): Farrell's filter alone asks
  /// for ~17 rad/s^2 of roll acceleration at a 20 deg step, ~17 deg of aileron at once, which
  /// the 120 deg/s servos deliver only by riding their rate limit for ~130 ms. Infinity
  /// restores the paper's form.
  CommandFilterConfig filter1{8.0, 1.0, Vec3(deg2rad(60), deg2rad(15), deg2rad(10)),
                              Vec3(deg2rad(60), deg2rad(30), deg2rad(30)), Vec3::Constant(deg2rad(240))};
  /// Filter 2 on the raw virtual rate command: wn 40, zeta 0.8, no limits.
  CommandFilterConfig filter2{40.0, 0.8, Vec3::Constant(1e9), Vec3::Constant(1e9), Vec3::Constant(1e9)};
  /// Bounds on the robust terms (the paper has none; spec: they must not wind up).
  Vec3 zeta1_limit_rad = Vec3::Constant(0.01);    ///< = 2 rad/s of unmodelled x1_dot at Ts = 5 ms
  Vec3 zeta2_limit_radps = Vec3::Constant(0.05);  ///< = 10 rad/s^2 of unmodelled x2_dot
  double fil_gain = 0.0;    ///< gain of Fil(u_d,prev - u_m) (paper never defines it)
  double fil_alpha = 1.0;   ///< first-order low-pass coefficient of Fil (1 = no filtering)
  double surface_limit_rad = deg2rad(25.0);
};

struct DtibsInput {
  Vec3 x1 = Vec3::Zero();   ///< [phi alpha beta] (rad)
  Vec3 x2 = Vec3::Zero();   ///< [p q r] (rad/s)
  Vec3 u_m = Vec3::Zero();  ///< measured servo positions (rad)
  Vec3 y_r = Vec3::Zero();  ///< reference [phi alpha beta] (rad)
  KnownInputs known;        ///< V, phi, theta, thrust (measured)
};

struct DtibsOutput {
  Vec3 delta_cmd = Vec3::Zero();  ///< surface command u_d (rad), saturated
  Vec3 y_c = Vec3::Zero(), ydot_c = Vec3::Zero();
  Vec3 x2c = Vec3::Zero(), x2c_dot = Vec3::Zero();
  Vec3 z1 = Vec3::Zero(), z2 = Vec3::Zero();
  Vec3 zeta1 = Vec3::Zero(), zeta2 = Vec3::Zero();
  std::uint16_t saturated = 0;  ///< bits 0-2: surface a/e/r at its limit; 3-5: zeta1 clamped; 6-8: zeta2 clamped
};

class DtibsController {
 public:
  DtibsController(const DtibsConfig& config, const AirframeConfig& nominal);

  const DtibsOutput& step(const DtibsInput& in);
  const DtibsOutput& output() const { return out_; }
  const DtibsConfig& config() const { return config_; }

 private:
  DtibsConfig config_;
  AttitudeModel model_;
  CommandFilter filter1_, filter2_;
  bool started_ = false;
  // values of the previous sample
  Vec3 z1_prev_, z2_prev_, x2_prev_, x2c_raw_prev_, u_d_prev_, fil_state_;
  Mat3 g1Ts_prev_;
  DtibsOutput out_;
};

}  // namespace fcs
