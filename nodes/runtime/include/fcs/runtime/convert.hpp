#pragma once
// Conversions between the IDL topic types and the core's structs. Lossless:
// doubles are copied bit for bit, so a node set in lockstep computes exactly
// what fcs_sim computes.
#include <cstdint>

// The structs only, not their PubSubTypes: fcs_sim converts without linking Fast DDS.
#include "actuators.h"
#include "estimate.h"
#include "faults.h"
#include "fcs/core/closed_loop.hpp"
#include "fcs/runtime/clock.hpp"
#include "health.h"
#include "plant.h"
#include "reference.h"
#include "sensors.h"

namespace fcs::runtime {


/// Fills a header: version, stamp_ns = now, sample stamp, step (seq is set by the Writer).
void stampHeader(msg::Header& h, std::uint16_t version, std::int64_t sample_stamp_ns, std::int64_t step);

/// `step` is the step at which the sample is delivered; s.t_s stays the time it was taken
/// (they differ by the injector's delay). fromMsg sets step from the header.
msg::SensorSample toMsg(const SensorSample& s, std::int64_t step);
SensorSample fromMsg(const msg::SensorSample& m);

msg::PlantTruth toMsg(const PlantTruth& t);
PlantTruth fromMsg(const msg::PlantTruth& m);

msg::StateEstimate toMsg(const EkfOutput& e, double t_s, std::int64_t step);
EkfOutput fromMsg(const msg::StateEstimate& m);

msg::AttitudeReference toReferenceMsg(const Vec3& y_r, double t_s, std::int64_t step);
Vec3 fromMsg(const msg::AttitudeReference& m);

/// `sample_stamp_ns`: the stamp of the measurement the command was computed from.
msg::ActuatorCommand toCommandMsg(const Vec3& delta_cmd_rad, msg::ControllerMode mode, std::int64_t sample_stamp_ns,
                                  std::int64_t step);
Vec3 fromMsg(const msg::ActuatorCommand& m);

/// isolated, cause: the FDI's isolated channels of the estimate the controller used (EkfOutput::isolated).
msg::ControllerStatus toStatusMsg(const DtibsOutput& o, double t_s, std::int64_t step, msg::ControllerMode mode,
                                  std::uint8_t isolated = 0, const std::array<FdiTest, 5>& cause = {});

/// Fault modes of the noise injector (fcs/noise/faults). fromMsg leaves
/// checking to faultProblem (sensor_faults.hpp): an unknown kind stays out of range.
SensorFault fromMsg(const msg::SensorFaultMsg& m);
msg::SensorFaultMsg toMsg(const SensorFault& f, bool relative);

/// "READY", "RUNNING", ... (idl/health.idl), as fcs_echo and fcs_launch print a node's state.
const char* nodeStateName(msg::NodeState s);
/// "NOMINAL", "DEGRADED_RAW", "HOLD_TRIM" (idl/actuators.idl), as fcs_top and fcs_monitor_node print a mode.
const char* controllerModeName(msg::ControllerMode m);

/// Simulated time as a sample stamp (ns), for lockstep headers.
inline std::int64_t simStampNs(double t_s) { return static_cast<std::int64_t>(t_s * 1e9 + 0.5); }

}  // namespace fcs::runtime
