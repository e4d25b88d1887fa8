#include "util/dds_security.h"

#include <unistd.h>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>

#include "util/text_distance.h"

namespace plexus::internal {

namespace {

bool IsSegmentCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

std::string FileUri(const std::string& directory, const std::string& file) {
  return "file://" + std::filesystem::absolute(directory + "/" + file).string();
}

}  // namespace

const std::vector<std::string>& EnclaveFiles() {
  static const std::vector<std::string> files = {
      "identity_ca.cert.pem",    "cert.pem",       "key.pem",
      "permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"};
  return files;
}

std::string CheckEnclaveName(const std::string& enclave) {
  if (enclave.size() < 2 || enclave.front() != '/' || enclave.back() == '/') {
    return "enclave " + util::Quoted(enclave) +
           " is no enclave name: a path such as \"/robot/drivers\" (\"/\" then letters, digits, "
           "'_' or '-', per segment)";
  }
  for (std::size_t i = 1; i < enclave.size(); ++i) {
    const char c = enclave[i];
    if (c == '/' ? enclave[i - 1] == '/' : !IsSegmentCharacter(c)) {
      return "enclave " + util::Quoted(enclave) + ": character " + std::to_string(i + 1) + " ('" +
             std::string(1, c) + "') is not allowed; a segment holds letters, digits, '_' and '-'";
    }
  }
  return "";
}

std::string EnclaveDirectory(const std::string& keystore, const std::string& enclave) {
  return keystore + "/enclaves" + enclave;
}

std::string CheckSecurity(const SecuritySpec& security) {
  if (security.enclave.empty()) return "";
  if (std::string problem = CheckEnclaveName(security.enclave); !problem.empty()) return problem;
  if (security.keystore.empty()) {
    return "enclave " + util::Quoted(security.enclave) +
           " needs a keystore: give --keystore DIR or set $PLEXUS_KEYSTORE (`plexus security "
           "create-keystore DIR` makes one)";
  }
  if (!std::filesystem::is_directory(security.keystore + "/enclaves")) {
    return "keystore " + util::Quoted(security.keystore) +
           " is no keystore (it has no enclaves/ directory); `plexus security create-keystore "
           "DIR` makes one";
  }
  const std::string directory = EnclaveDirectory(security.keystore, security.enclave);
  if (!std::filesystem::is_directory(directory)) {
    return "keystore " + util::Quoted(security.keystore) + " has no enclave " +
           util::Quoted(security.enclave) + " (no " + directory +
           "); `plexus security create-enclaves SYSTEM --keystore DIR` makes the enclaves of a "
           "system";
  }
  for (const std::string& file : EnclaveFiles()) {
    const std::string path = directory + "/" + file;
    if (access(path.c_str(), R_OK) != 0) {
      return "enclave " + util::Quoted(security.enclave) + ": " + path +
             (std::filesystem::exists(path) ? " cannot be read" : " is missing") +
             "; `plexus security create-enclaves` writes it";
    }
  }
  return "";
}

void ApplySecurity(const SecuritySpec& security,
                   eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (security.enclave.empty()) return;
  const std::string directory = EnclaveDirectory(security.keystore, security.enclave);
  auto& properties = qos.properties().properties();
  const auto set = [&](const std::string& name, const std::string& value) {
    properties.emplace_back(name, value);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", FileUri(directory, "identity_ca.cert.pem"));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", FileUri(directory, "cert.pem"));
  set("dds.sec.auth.builtin.PKI-DH.private_key", FileUri(directory, "key.pem"));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca",
      FileUri(directory, "permissions_ca.cert.pem"));
  set("dds.sec.access.builtin.Access-Permissions.governance", FileUri(directory, "governance.p7s"));
  set("dds.sec.access.builtin.Access-Permissions.permissions",
      FileUri(directory, "permissions.p7s"));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace plexus::internal
