#include "fcs/runtime/dds.hpp"

#include <optional>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "fcs/config/load.hpp"
#include "fcs/runtime/security.hpp"

namespace fcs::runtime {

void loadProfiles(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file))
    throw config::ConfigError(file.string(), "", "DDS profiles file not found");
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file.string()) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw config::ConfigError(file.string(), "", "not a valid Fast DDS XML profiles file (see the XMLPARSER lines above)");
}

void checkProfiles(const std::filesystem::path& file, const std::string& participant_profile) {
  namespace xml = eprosima::fastrtps::xmlparser;
  const auto missing = [&](const std::string& kind, const std::string& name) {
    throw config::ConfigError(file.string(), name,
                              "no " + kind + " profile named '" + name + "' (the nodes need the participant profile "
                              "given by --profile and fcs_state_writer, fcs_state_reader, fcs_lockstep_reader)");
  };
  eprosima::fastrtps::ParticipantAttributes participant;
  if (xml::XMLProfileManager::fillParticipantAttributes(participant_profile, participant, false) != xml::XMLP_ret::XML_OK)
    missing("participant", participant_profile);
  eprosima::fastrtps::PublisherAttributes writer;
  if (xml::XMLProfileManager::fillPublisherAttributes("fcs_state_writer", writer, false) != xml::XMLP_ret::XML_OK)
    missing("data_writer", "fcs_state_writer");
  for (const char* reader : {"fcs_state_reader", "fcs_lockstep_reader"}) {
    eprosima::fastrtps::SubscriberAttributes attributes;
    if (xml::XMLProfileManager::fillSubscriberAttributes(reader, attributes, false) != xml::XMLP_ret::XML_OK)
      missing("data_reader", reader);
  }
}

Participant::Participant(const DdsOptions& o)
    : reader_profile_(o.reader_profile),
      publish_thread_(o.publish_thread),
      publisher_fifo_priority_(o.publisher_fifo_priority) {
  // Checked first: a missing security file is a configuration error, before any entity exists.
  const std::optional<SecurityFiles> security =
      o.secure_dir.empty() ? std::nullopt : std::optional(securityFiles(o.secure_dir, o.name));
  loadProfiles(o.profiles_file);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(o.participant_profile, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("no participant profile '" + o.participant_profile + "' in " + o.profiles_file.string());
  qos.name(o.name);
  if (security) enableSecurity(qos, *security);
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(o.domain), qos);
  if (!participant_)
    throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(o.domain) +
                             (security ? " (DDS-Security: see the SECURITY errors above; are the files of " +
                                             o.secure_dir.string() + " one set?)"
                                       : std::string()));
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw std::runtime_error("cannot create DDS publisher/subscriber");
  }
}

bool Participant::flush(double max_wait_s) {
  return publisher_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(max_wait_s)) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace fcs::runtime
