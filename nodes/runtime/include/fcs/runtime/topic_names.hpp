#pragma once
// Topic names of DESIGN.md and the IDL type of each, without DDS: for fcs_sim's MCAP files
// as well as the node set (topics.hpp: the typed endpoints).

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

}  // namespace fcs::runtime
