#pragma once
// fcs_replay's reading of an MCAP recording: its fcs/sensors/clean samples, decoded.
#include <string>
#include <vector>

#include "sensorsPubSubTypes.h"

namespace fcs::tools {

/// The recording's fcs/sensors/clean samples, steps consecutive; throws std::runtime_error
/// "FILE: byte OFFSET: what" for a cut or corrupt file, or "FILE: what" for a file
/// without those samples or with a gap in their steps.
std::vector<msg::SensorSample> loadSensorMcap(const std::string& file);

}  // namespace fcs::tools
