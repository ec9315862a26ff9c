#pragma once
// The typed endpoints of each topic of DESIGN.md (the names: topic_names.hpp).
#include "fcs/msg/pubsub_types.hpp"
#include "fcs/runtime/convert.hpp"
#include "fcs/runtime/dds.hpp"
#include "fcs/runtime/queued_writer.hpp"
#include "fcs/runtime/topic_names.hpp"

namespace fcs::runtime {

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
