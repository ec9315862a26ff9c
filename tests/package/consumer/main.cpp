// Uses the installed fcs package: runs a few ClosedLoop steps of the default
// ClosedLoopConfig (fcs::core), loads the installed config (fcs::config), and
// serializes one msg::SensorSample with its PubSubType (fcs::idl, fcs::runtime).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "fcs/config/load.hpp"
#include "fcs/core/closed_loop.hpp"
#include "fcs/msg/sensorsPubSubTypes.h"
#include "fcs/runtime/convert.hpp"

int main() {
  std::printf("fcs package consumer: fcs %s\n", FCS_VERSION_STRING);

  const fcs::ClosedLoopConfig config;  // defaults: the paper scenario
  fcs::ClosedLoop loop(config);
  constexpr int kSteps = 20;
  for (int i = 0; i < kSteps; ++i) loop.step();
  const fcs::ClosedLoopSample& s = loop.step();
  if (!std::isfinite(s.truth.alpha_rad) || !std::isfinite(s.measured.V())) {
    std::printf("closed loop: non-finite state\n");
    return 1;
  }
  std::printf("closed loop: %lld steps, t=%.3f s, V=%.2f m/s\n", static_cast<long long>(loop.steps()),
              s.truth.t_s, s.truth.V_mps);

  const fcs::ClosedLoopConfig installed = fcs::config::loadConfig(FCS_CONFIG_DIR, "paper");
  std::printf("installed config: scenarios");
  for (const std::string& name : fcs::config::availableScenarios(FCS_CONFIG_DIR)) std::printf(" %s", name.c_str());
  std::printf(", paper %.1f s\n", installed.scenario.duration_s);

  fcs::msg::SensorSample msg = fcs::runtime::toMsg(s.measured, loop.steps());
  fcs::msg::SensorSamplePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  fcs::msg::SensorSample back;
  if (!type.serialize(&msg, &payload) || !type.deserialize(&payload, &back)) {
    std::printf("SensorSample: serialization failed\n");
    return 1;
  }
  const double a = msg.alpha_rad(), b = back.alpha_rad();
  const bool same = back == msg && std::memcmp(&a, &b, sizeof a) == 0;
  std::printf("SensorSample %s: %u bytes, round trip %s\n", type.getName(), payload.length, same ? "OK" : "MISMATCH");
  return same ? 0 : 1;
}
