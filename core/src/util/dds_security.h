// DDS Security for a Plexus participant (docs/deployment.md, "Security"): the built-in plugins of
// Fast DDS (PKI-DH authentication, permissions access control, AES-GCM-GMAC encryption) turned on
// with the files of one enclave of a keystore laid out as `ros2 security` lays it out:
// KEYSTORE/enclaves/<enclave>/{cert.pem, key.pem, identity_ca.cert.pem, permissions_ca.cert.pem,
// governance.p7s, permissions.p7s}. `plexus security` (launch/keystore.h) writes them.
#pragma once

#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace plexus::internal {

struct SecuritySpec {
  std::string keystore;  // the keystore's directory
  std::string enclave;   // "/robot/drivers"; empty: the participant is not secured
};

// The files a participant of an enclave needs, in the order they are checked.
const std::vector<std::string>& EnclaveFiles();

// Why `enclave` is no enclave name (a path of one or more "/" + [A-Za-z0-9_-]+ segments), or "".
std::string CheckEnclaveName(const std::string& enclave);

// KEYSTORE/enclaves/<enclave without its leading '/'>.
std::string EnclaveDirectory(const std::string& keystore, const std::string& enclave);

// Why a participant of `security` could not be created (no keystore, a bad enclave name, a file
// of the enclave missing or unreadable, each named), or "" when it can be, or is not secured.
// Fast DDS itself says only "initialization error", so this is checked first.
std::string CheckSecurity(const SecuritySpec& security);

// Adds the security plugins' properties to `qos` (nothing when the enclave is empty).
void ApplySecurity(const SecuritySpec& security, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace plexus::internal
