#pragma once
// DDS-Security for a participant (docs/security.md): the files of one identity
// in a directory made by launch_scripts/make_security.sh, and the dds.sec.*
// properties that make Fast DDS's builtin plugins (PKI-DH authentication,
// Access-Permissions, AES-GCM-GMAC crypto) use them.
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <string>

namespace fcs::runtime {

struct SecurityFiles {
  std::filesystem::path identity_ca;   ///< DIR/ca_cert.pem: identity and permissions CA
  std::filesystem::path governance;    ///< DIR/governance.smime (signed by the CA)
  std::filesystem::path certificate;   ///< DIR/<identity>/cert.pem
  std::filesystem::path private_key;   ///< DIR/<identity>/key.pem
  std::filesystem::path permissions;   ///< DIR/<identity>/permissions.smime (signed by the CA)
};

/// The files of `identity` in `dir`, each checked to be a readable regular file:
/// throws config::ConfigError naming the first missing or unreadable one (so the
/// node exits 2 before creating any DDS entity; Fast DDS would only log an error
/// and return a null participant).
SecurityFiles securityFiles(const std::filesystem::path& dir, const std::string& identity);

/// Sets the dds.sec.* properties of the builtin plugins on `qos` (absolute file:// URIs).
void enableSecurity(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files);

}  // namespace fcs::runtime
