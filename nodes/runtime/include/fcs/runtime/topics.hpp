#pragma once
// Topic names of DESIGN.md, and the typed endpoints of each.
#include "fcs/runtime/convert.hpp"
#include "fcs/runtime/dds.hpp"
#include "fcs/runtime/queued_writer.hpp"

namespace fcs::runtime {

inline constexpr const char* kTopicClock = "fcs/clock";
inline constexpr const char* kTopicTruth = "fcs/plant/truth";
inline constexpr const char* kTopicSensorsClean = "fcs/sensors/clean";
inline constexpr const char* kTopicSensorsMeasured = "fcs/sensors/measured";
inline constexpr const char* kTopicEstimate = "fcs/estimate";
inline constexpr const char* kTopicReference = "fcs/reference";
inline constexpr const char* kTopicCommand = "fcs/actuators/command";
inline constexpr const char* kTopicControllerStatus = "fcs/controller/status";
inline constexpr const char* kTopicHealth = "fcs/health";
inline constexpr const char* kTopicNoiseFaults = "fcs/noise/faults";

/// Every fcs topic with its IDL type; single_writer: one writer owns it (a second one is
/// detected and not used, writer_arbiter.hpp; a node-set file may declare one publisher only).
struct TopicInfo {
  const char* name;
  const char* type;
  bool single_writer;
};
inline constexpr TopicInfo kTopicTable[] = {
    {kTopicClock, "fcs::msg::SimTick", true},
    {kTopicTruth, "fcs::msg::PlantTruth", true},
    {kTopicSensorsClean, "fcs::msg::SensorSample", true},
    {kTopicSensorsMeasured, "fcs::msg::SensorSample", true},
    {kTopicEstimate, "fcs::msg::StateEstimate", true},
    {kTopicReference, "fcs::msg::AttitudeReference", true},
    {kTopicCommand, "fcs::msg::ActuatorCommand", true},
    {kTopicControllerStatus, "fcs::msg::ControllerStatus", false},
    {kTopicHealth, "fcs::msg::NodeHealth", false},
    {kTopicNoiseFaults, "fcs::msg::FaultCommand", false},
};

using SensorWriter = QueuedWriter<msg::SensorSample, msg::SensorSamplePubSubType>;
using SensorReader = Reader<msg::SensorSample, msg::SensorSamplePubSubType>;
using TruthWriter = QueuedWriter<msg::PlantTruth, msg::PlantTruthPubSubType>;
using TickWriter = QueuedWriter<msg::SimTick, msg::SimTickPubSubType>;
using TickReader = Reader<msg::SimTick, msg::SimTickPubSubType>;
using EstimateWriter = QueuedWriter<msg::StateEstimate, msg::StateEstimatePubSubType>;
using EstimateReader = Reader<msg::StateEstimate, msg::StateEstimatePubSubType>;
using ReferenceWriter = QueuedWriter<msg::AttitudeReference, msg::AttitudeReferencePubSubType>;
using ReferenceReader = Reader<msg::AttitudeReference, msg::AttitudeReferencePubSubType>;
using CommandWriter = QueuedWriter<msg::ActuatorCommand, msg::ActuatorCommandPubSubType>;
using CommandReader = Reader<msg::ActuatorCommand, msg::ActuatorCommandPubSubType>;
using StatusWriter = QueuedWriter<msg::ControllerStatus, msg::ControllerStatusPubSubType>;
using HealthReader = Reader<msg::NodeHealth, msg::NodeHealthPubSubType>;
using FaultCommandReader = Reader<msg::FaultCommand, msg::FaultCommandPubSubType>;

}  // namespace fcs::runtime
