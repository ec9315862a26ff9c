#include "replay_mcap.hpp"

#include <stdexcept>

#include "fcs/msg/mcap_topics.hpp"
#include "fcs/runtime/topics.hpp"

namespace fcs::tools {

std::vector<msg::SensorSample> loadSensorMcap(const std::string& file) {
  std::vector<msg::SensorSample> rows;
  try {
    rows = msg::McapTopics(file).read<msg::SensorSample>(runtime::kTopicSensorsClean);
  } catch (const mcap::FormatError& e) {
    throw std::runtime_error(std::string(e.what()) +
                             (e.problem().find("cut short") != std::string::npos
                                  ? " (`fcs_record recover IN OUT` rewrites what its complete chunks hold)"
                                  : ""));
  }
  if (rows.empty()) throw std::runtime_error(file + ": no " + std::string(runtime::kTopicSensorsClean) + " messages");
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].header().step() != rows[i - 1].header().step() + 1)
      throw std::runtime_error(file + ": " + runtime::kTopicSensorsClean + " message " + std::to_string(i) + ": step " +
                               std::to_string(rows[i].header().step()) + " does not follow step " +
                               std::to_string(rows[i - 1].header().step()));
  return rows;
}

}  // namespace fcs::tools
