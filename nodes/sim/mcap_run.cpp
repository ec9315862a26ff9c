#include "mcap_run.hpp"

#include <map>

#include "fcs/msg/cdr.hpp"
#include "fcs/msg/fields.hpp"
#include "fcs/msg/idl_schemas.hpp"
#include "fcs/runtime/convert.hpp"
#include "fcs/runtime/topic_names.hpp"

namespace fcs::sim {

using namespace fcs::runtime;

struct McapRunWriter::Impl {
  explicit Impl(const std::filesystem::path& path, const mcap::WriterOptions& o) : writer(path, o) {}

  /// A topic's channel (and its type's schema) on first use.
  template <class Msg>
  std::uint16_t channel(const char* topic) {
    if (const auto it = channels.find(topic); it != channels.end()) return it->second;
    const std::string type = msg::TypeInfo<Msg>::kName;
    auto schema = schemas.find(type);
    if (schema == schemas.end()) {
      const msg::IdlSchema* idl = msg::idlSchemaOf(type);
      if (!idl) throw std::logic_error("no IDL schema for " + type);
      schema = schemas.emplace(type, writer.addSchema(idl->type, "omgidl", idl->text)).first;
    }
    return channels[topic] = writer.addChannel(schema->second, topic, "cdr", {{"source", "fcs_sim (in-process)"}});
  }

  template <class Msg>
  void put(const char* topic, Msg& m, std::int64_t k) {
    const std::uint16_t id = channel<Msg>(topic);
    msg::Header& h = m.header();
    h.stamp_ns(h.sample_stamp_ns());  // sim time: the run has no wall clock
    h.seq(static_cast<std::uint64_t>(k + 1));
    h.strength(2);  // a primary's (DdsOptions::strength)
    msg::encodeCdr(m, payload);  // the bytes the node set's PubSubType puts on the wire
    writer.write(id, static_cast<std::uint32_t>(h.seq()), h.stamp_ns(), h.stamp_ns(), payload.data(),
                 static_cast<std::uint32_t>(payload.size()));
  }

  mcap::Writer writer;
  std::map<std::string, std::uint16_t> schemas, channels;
  std::vector<std::uint8_t> payload;
  Vec3 flown_rad = Vec3::Zero();  // the surfaces' command the plant flew on to reach this step
  bool first = true;
};

McapRunWriter::McapRunWriter(const std::filesystem::path& path, const mcap::WriterOptions& options)
    : impl_(std::make_unique<Impl>(path, options)) {}
McapRunWriter::~McapRunWriter() = default;

void McapRunWriter::write(const ClosedLoopSample& s) {
  Impl& w = *impl_;
  const std::int64_t k = s.truth.step;
  // As the plant node: truth with what it flew on (at step 0 the surfaces sit at the start's servo positions).
  if (w.first) w.flown_rad = s.truth.servo_rad;
  msg::PlantTruth truth = toMsg(s.truth);
  for (std::size_t i = 0; i < 3; ++i) truth.delta_cmd_rad()[i] = w.flown_rad(static_cast<Eigen::Index>(i));
  w.put(kTopicTruth, truth, k);
  msg::SensorSample clean = toMsg(s.clean, k);
  w.put(kTopicSensorsClean, clean, k);
  msg::AttitudeReference reference = toReferenceMsg(s.y_r, s.truth.t_s, k);
  w.put(kTopicReference, reference, k);
  msg::SensorSample measured = toMsg(s.measured, k);
  w.put(kTopicSensorsMeasured, measured, k);
  msg::StateEstimate estimate = toMsg(s.estimate, s.measured.t_s, k);
  w.put(kTopicEstimate, estimate, k);
  const auto mode = static_cast<msg::ControllerMode>(static_cast<std::uint8_t>(s.mode));
  msg::ActuatorCommand command = toCommandMsg(s.delta_cmd, mode, simStampNs(s.measured.t_s), k);
  w.put(kTopicCommand, command, k);
  msg::ControllerStatus status = toStatusMsg(s.control, s.measured.t_s, k, mode, s.isolated, s.isolation_cause);
  w.put(kTopicControllerStatus, status, k);
  w.flown_rad = s.delta_applied;
  w.first = false;
}

void McapRunWriter::close() { impl_->writer.close(); }

}  // namespace fcs::sim
