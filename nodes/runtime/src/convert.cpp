#include "fcs/runtime/convert.hpp"

namespace fcs::runtime {
namespace {

template <int N, class Array, class Vec>
void copyOut(Array& a, const Vec& v) {
  for (int i = 0; i < N; ++i) a[static_cast<std::size_t>(i)] = v[i];
}
template <int N, class Vec, class Array>
void copyIn(Vec& v, const Array& a) {
  for (int i = 0; i < N; ++i) v[i] = a[static_cast<std::size_t>(i)];
}

}  // namespace

void stampHeader(msg::Header& h, std::uint16_t version, std::int64_t sample_stamp_ns, std::int64_t step) {
  h.version(version);
  h.stamp_ns(static_cast<std::uint64_t>(realtimeNs()));
  h.sample_stamp_ns(static_cast<std::uint64_t>(sample_stamp_ns));
  h.step(step);
}

msg::SensorSample toMsg(const SensorSample& s, std::int64_t step) {
  msg::SensorSample m;
  stampHeader(m.header(), msg::SENSOR_SAMPLE_VERSION, simStampNs(s.t_s), step);
  m.t_s(s.t_s);
  m.alpha_rad(s.y[ch::kAlpha]);
  m.beta_rad(s.y[ch::kBeta]);
  m.p_radps(s.y[ch::kP]);
  m.q_radps(s.y[ch::kQ]);
  m.r_radps(s.y[ch::kR]);
  m.phi_rad(s.y[ch::kPhi]);
  m.theta_rad(s.y[ch::kTheta]);
  m.psi_rad(s.y[ch::kPsi]);
  m.V_mps(s.y[ch::kV]);
  m.h_m(s.y[ch::kH]);
  copyOut<3>(m.servo_rad(), s.servo());
  m.thrust_N(s.thrust_N);
  return m;
}

SensorSample fromMsg(const msg::SensorSample& m) {
  SensorSample s;
  s.step = m.header().step();
  s.t_s = m.t_s();
  s.y[ch::kAlpha] = m.alpha_rad();
  s.y[ch::kBeta] = m.beta_rad();
  s.y[ch::kP] = m.p_radps();
  s.y[ch::kQ] = m.q_radps();
  s.y[ch::kR] = m.r_radps();
  s.y[ch::kPhi] = m.phi_rad();
  s.y[ch::kTheta] = m.theta_rad();
  s.y[ch::kPsi] = m.psi_rad();
  s.y[ch::kV] = m.V_mps();
  s.y[ch::kH] = m.h_m();
  for (int i = 0; i < 3; ++i) s.y[ch::kServoA + i] = m.servo_rad()[static_cast<std::size_t>(i)];
  s.thrust_N = m.thrust_N();
  return s;
}

msg::PlantTruth toMsg(const PlantTruth& t) {
  msg::PlantTruth m;
  stampHeader(m.header(), msg::PLANT_TRUTH_VERSION, simStampNs(t.t_s), t.step);
  m.t_s(t.t_s);
  copyOut<12>(m.x(), t.x);
  copyOut<3>(m.servo_rad(), t.servo_rad);
  copyOut<3>(m.servo_rate_radps(), t.servo_rate_radps);
  copyOut<3>(m.surface_rad(), t.surface_rad);
  m.V_mps(t.V_mps);
  m.alpha_rad(t.alpha_rad);
  m.beta_rad(t.beta_rad);
  m.thrust_N(t.thrust_N);
  return m;
}

PlantTruth fromMsg(const msg::PlantTruth& m) {
  PlantTruth t;
  t.step = m.header().step();
  t.t_s = m.t_s();
  copyIn<12>(t.x, m.x());
  copyIn<3>(t.servo_rad, m.servo_rad());
  copyIn<3>(t.servo_rate_radps, m.servo_rate_radps());
  copyIn<3>(t.surface_rad, m.surface_rad());
  t.V_mps = m.V_mps();
  t.alpha_rad = m.alpha_rad();
  t.beta_rad = m.beta_rad();
  t.thrust_N = m.thrust_N();
  return t;
}

msg::StateEstimate toMsg(const EkfOutput& e, double t_s, std::int64_t step) {
  msg::StateEstimate m;
  stampHeader(m.header(), msg::STATE_ESTIMATE_VERSION, simStampNs(t_s), step);
  m.t_s(t_s);
  copyOut<5>(m.x_hat(), e.x_hat);
  copyOut<5>(m.P_diag(), e.P_diag);
  copyOut<5>(m.innovation(), e.innovation);
  m.nis(e.nis);
  m.valid(e.valid);
  m.updated(e.updated);
  m.outlier(e.outlier);
  m.outliers(e.outliers);
  copyOut<5>(m.bias_hat(), e.bias_hat);
  copyOut<5>(m.model_error_hat(), e.model_error_hat);
  m.phi_model_error_hat(e.phi_model_error_hat_radps);
  copyOut<5>(m.innovation_sd(), e.innovation_sd);
  m.isolated(e.isolated);
  for (std::size_t i = 0; i < 5; ++i) m.isolation_cause()[i] = static_cast<std::uint8_t>(e.isolation_cause[i]);
  return m;
}

EkfOutput fromMsg(const msg::StateEstimate& m) {
  EkfOutput e;
  copyIn<5>(e.x_hat, m.x_hat());
  copyIn<5>(e.P_diag, m.P_diag());
  copyIn<5>(e.innovation, m.innovation());
  e.nis = m.nis();
  e.valid = m.valid();
  e.updated = m.updated();
  e.outlier = m.outlier();
  e.outliers = m.outliers();
  copyIn<5>(e.bias_hat, m.bias_hat());
  copyIn<5>(e.model_error_hat, m.model_error_hat());
  e.phi_model_error_hat_radps = m.phi_model_error_hat();
  copyIn<5>(e.innovation_sd, m.innovation_sd());
  e.isolated = m.isolated();
  for (std::size_t i = 0; i < 5; ++i) e.isolation_cause[i] = static_cast<FdiTest>(m.isolation_cause()[i]);
  return e;
}

msg::AttitudeReference toReferenceMsg(const Vec3& y_r, double t_s, std::int64_t step) {
  msg::AttitudeReference m;
  stampHeader(m.header(), msg::ATTITUDE_REFERENCE_VERSION, simStampNs(t_s), step);
  m.t_s(t_s);
  m.phi_rad(y_r[att::kPhi]);
  m.alpha_rad(y_r[att::kAlpha]);
  m.beta_rad(y_r[att::kBeta]);
  return m;
}

Vec3 fromMsg(const msg::AttitudeReference& m) { return {m.phi_rad(), m.alpha_rad(), m.beta_rad()}; }

msg::ActuatorCommand toCommandMsg(const Vec3& delta_cmd, msg::ControllerMode mode, std::int64_t sample_stamp_ns,
                                  std::int64_t step) {
  msg::ActuatorCommand m;
  stampHeader(m.header(), msg::ACTUATOR_COMMAND_VERSION, sample_stamp_ns, step);
  copyOut<3>(m.delta_cmd_rad(), delta_cmd);
  m.mode(mode);
  return m;
}

Vec3 fromMsg(const msg::ActuatorCommand& m) {
  Vec3 v;
  copyIn<3>(v, m.delta_cmd_rad());
  return v;
}

msg::ControllerStatus toStatusMsg(const DtibsOutput& o, double t_s, std::int64_t step, msg::ControllerMode mode,
                                  std::uint8_t isolated, const std::array<FdiTest, 5>& cause) {
  msg::ControllerStatus m;
  stampHeader(m.header(), msg::CONTROLLER_STATUS_VERSION, simStampNs(t_s), step);
  m.t_s(t_s);
  copyOut<3>(m.y_c(), o.y_c);
  copyOut<3>(m.ydot_c(), o.ydot_c);
  copyOut<3>(m.x2c(), o.x2c);
  copyOut<3>(m.z1(), o.z1);
  copyOut<3>(m.z2(), o.z2);
  copyOut<3>(m.zeta1(), o.zeta1);
  copyOut<3>(m.zeta2(), o.zeta2);
  m.saturated(o.saturated);
  m.mode(mode);
  m.isolated(isolated);
  for (std::size_t i = 0; i < 5; ++i) m.isolation_cause()[i] = static_cast<std::uint8_t>(cause[i]);
  return m;
}

SensorFault fromMsg(const msg::SensorFaultMsg& m) {
  SensorFault f;
  f.kind = static_cast<FaultKind>(static_cast<std::uint8_t>(m.kind()));
  f.channels = m.channels();
  f.start_s = m.start_s();
  f.end_s = m.end_s();
  f.probability = m.probability();
  f.burst_samples = m.burst_samples();
  f.magnitude = m.magnitude();
  f.delay_samples = m.delay_samples();
  return f;
}

msg::SensorFaultMsg toMsg(const SensorFault& f, bool relative) {
  msg::SensorFaultMsg m;
  m.kind(static_cast<msg::FaultKindMsg>(static_cast<std::uint8_t>(f.kind)));
  m.channels(f.channels);
  m.start_s(f.start_s);
  m.end_s(f.end_s);
  m.relative(relative);
  m.probability(f.probability);
  m.burst_samples(f.burst_samples);
  m.magnitude(f.magnitude);
  m.delay_samples(f.delay_samples);
  return m;
}

const char* nodeStateName(msg::NodeState s) {
  switch (s) {
    case msg::NODE_STARTING: return "STARTING";
    case msg::NODE_READY: return "READY";
    case msg::NODE_RUNNING: return "RUNNING";
    case msg::NODE_DEGRADED: return "DEGRADED";
    case msg::NODE_STOPPING: return "STOPPING";
  }
  return "?";
}

const char* controllerModeName(msg::ControllerMode m) {
  switch (m) {
    case msg::MODE_NOMINAL: return "NOMINAL";
    case msg::MODE_DEGRADED_RAW: return "DEGRADED_RAW";
    case msg::MODE_HOLD_TRIM: return "HOLD_TRIM";
    case msg::MODE_DEGRADED_SENSOR: return "DEGRADED_SENSOR";
  }
  return "?";
}

}  // namespace fcs::runtime
