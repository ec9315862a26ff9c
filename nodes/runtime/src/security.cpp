#include "fcs/runtime/security.hpp"

#include <fstream>

#include "fcs/config/load.hpp"

namespace fcs::runtime {
namespace {

std::filesystem::path checked(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw config::ConfigError(file.string(), "", "DDS-Security file not found (make the set with launch_scripts/make_security.sh DIR)");
  if (!std::ifstream(file).is_open()) throw config::ConfigError(file.string(), "", "DDS-Security file not readable");
  return std::filesystem::absolute(file);
}

}  // namespace

SecurityFiles securityFiles(const std::filesystem::path& dir, const std::string& identity) {
  SecurityFiles f;
  f.identity_ca = checked(dir / "ca_cert.pem");
  f.governance = checked(dir / "governance.smime");
  f.certificate = checked(dir / identity / "cert.pem");
  f.private_key = checked(dir / identity / "key.pem");
  f.permissions = checked(dir / identity / "permissions.smime");
  return f;
}

void enableSecurity(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& f) {
  auto& props = qos.properties().properties();
  const auto set = [&props](const std::string& name, const std::string& value) { props.emplace_back(name, value); };
  const auto uri = [](const std::filesystem::path& p) { return "file://" + p.string(); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.identity_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace fcs::runtime
