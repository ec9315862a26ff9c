#include "fcs/runtime/dds.hpp"

#include <cstdlib>
#include <optional>
#include <vector>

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

namespace {

// A participant's ownership strength travels in its user data, "fcs.strength=N", so that a
// consumer knows a writer's strength from discovery, before its first sample (lockstep);
// its vehicle follows, " fcs.vehicle=NAME", so that a monitor of every vehicle can tell
// whose samples it sees (a sample does not carry its writer's partition).
constexpr char kStrengthKey[] = "fcs.strength=";
constexpr char kVehicleKey[] = " fcs.vehicle=";

}  // namespace

void PeerDirectory::on_participant_discovery(dds::DomainParticipant*,
                                             eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
  std::array<std::uint8_t, 12> prefix{};
  for (std::size_t i = 0; i < prefix.size(); ++i) prefix[i] = info.info.m_guid.guidPrefix.value[i];
  std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
    peers_.erase(prefix);
    return;
  }
  Peer peer;
  peer.name = info.info.m_participantName.c_str();
  const std::vector<eprosima::fastrtps::rtps::octet>& data = info.info.m_userData.data_vec();
  const std::string text(data.begin(), data.end());
  if (text.rfind(kStrengthKey, 0) == 0) peer.strength = static_cast<std::uint16_t>(std::atoi(text.c_str() + sizeof kStrengthKey - 1));
  if (const auto at = text.find(kVehicleKey); at != std::string::npos) peer.vehicle = text.substr(at + sizeof kVehicleKey - 1);
  peers_[prefix] = peer;
}

PeerDirectory::Peer PeerDirectory::peerOf(const WriterId& w) const {
  std::array<std::uint8_t, 12> prefix{};
  for (std::size_t i = 0; i < prefix.size(); ++i) prefix[i] = w[i];
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = peers_.find(prefix);
  return it == peers_.end() ? Peer{} : it->second;
}

Participant::Participant(const DdsOptions& o)
    : reader_profile_(o.reader_profile),
      publish_thread_(o.publish_thread),
      publisher_fifo_priority_(o.publisher_fifo_priority),
      strength_(o.strength),
      peers_(std::make_unique<PeerDirectory>()) {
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
  const std::string user = kStrengthKey + std::to_string(o.strength) + (o.vehicle.empty() ? "" : kVehicleKey + o.vehicle);
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(user.begin(), user.end()));
  if (security) enableSecurity(qos, *security);
  // The listener takes discovery callbacks only (no status: the readers' own listeners get their data).
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(o.domain), qos, peers_.get(),
                                             dds::StatusMask::none());
  if (!participant_)
    throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(o.domain) +
                             (security ? " (DDS-Security: see the SECURITY errors above; are the files of " +
                                             o.secure_dir.string() + " one set?)"
                                       : std::string()));
  dds::PublisherQos pub_qos = dds::PUBLISHER_QOS_DEFAULT;
  dds::SubscriberQos sub_qos = dds::SUBSCRIBER_QOS_DEFAULT;
  if (!o.vehicle.empty()) {
    // (a writer in a wildcard partition would match every vehicle's readers: a monitor's never is)
    pub_qos.partition().push_back(o.vehicle == kEveryVehicle ? kMonitorPartition : o.vehicle.c_str());
    sub_qos.partition().push_back(o.vehicle.c_str());
  }
  publisher_ = participant_->create_publisher(pub_qos);
  subscriber_ = participant_->create_subscriber(sub_qos);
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
