// `plexus security`: a keystore laid out as `ros2 security` lays it out, and the enclaves of a
// system with their governance and permissions derived from its graphs (docs/deployment.md,
// "Security"). Keys, certificates and the S/MIME signatures Fast DDS requires come from Debian's
// openssl command, run as a child process.
//
//   KEYSTORE/public/ca.cert.pem (identity_ca.cert.pem, permissions_ca.cert.pem: the same CA)
//   KEYSTORE/private/ca.key.pem (identity_ca.key.pem, permissions_ca.key.pem)
//   KEYSTORE/enclaves/governance.xml, governance.p7s
//   KEYSTORE/enclaves/<enclave>/cert.pem, key.pem, identity_ca.cert.pem, permissions_ca.cert.pem,
//                               governance.p7s, permissions.xml, permissions.p7s
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "launch/system_check.h"
#include "plexus/status.h"

namespace plexus::launch {

// What one enclave may do: the topics its processes' components write and read, and the
// services of a host.
struct EnclaveGrant {
  std::string enclave;
  std::vector<std::string> processes;  // those that run in it, for the report
  std::set<std::string> publish;
  std::set<std::string> subscribe;
};

// The enclave a process runs in: its enclave=, else its graph's, else "/<system>/<process>".
std::string EnclaveOf(const SystemSpec& system, const CheckedProcess& process);

// The topics a host writes and reads besides its graph's (the runtime's services: diagnostics,
// log, clock, parameters), which the CLI knows.
struct HostServiceTopics {
  std::vector<std::string> written;
  std::vector<std::string> read;
};

// One grant per enclave of the checked system (processes sharing an enclave get the union), plus
// "/<system>/tools" for the DDS tools (subscribe to everything, publish parameter requests)
// unless a process uses that name. A bad enclave name is an error at its attribute.
std::vector<EnclaveGrant> DeriveGrants(const SystemSpec& system, const CheckedSystem& checked,
                                       const HostServiceTopics& services,
                                       std::vector<Diagnostic>& errors);

// The documents, as text (`domain`: the system's; unset: every domain id, 0 to 232).
std::string GovernanceXml(std::optional<int> domain);
std::string PermissionsXml(const EnclaveGrant& grant, std::optional<int> domain);

// Creates a keystore in `directory` (made if absent; refused if it already holds one).
Status CreateKeystore(const std::string& directory);
// Writes (or rewrites) the enclave of `grant` in `keystore`: a key, its certificate signed by the
// keystore's CA, the governance and its permissions, signed.
Status CreateEnclave(const std::string& keystore, const EnclaveGrant& grant,
                     std::optional<int> domain);

}  // namespace plexus::launch
