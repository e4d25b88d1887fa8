// `plexus security create-keystore DIR` and `plexus security create-enclaves SYSTEM --keystore
// DIR`: DDS Security's files for a system, as `ros2 security` makes them (launch/keystore.h,
// docs/deployment.md, "Security").
#include <iostream>

#include "cli/commands.h"
#include "cli/graph_loading.h"
#include "cli/system_loading.h"
#include "launch/keystore.h"
#include "runtime/dds_bridge.h"
#include "runtime/host.h"
#include "util/text_distance.h"

namespace plexus::cli {

const std::vector<std::string> kSecurityVerbs = {"create-keystore", "create-enclaves"};

namespace {

using util::Quoted;

// What every host writes and reads besides its graph (runtime/host.h, parameter_server.h,
// dds_bridge.h); its supervisor writes the graph's topics and diagnostics, which these cover.
launch::HostServiceTopics HostServices() {
  return {.written = {internal::kDiagnosticsTopic, internal::kClockTopic, internal::kLogTopic,
                      internal::kParameterReplyTopic, internal::kParameterEventTopic,
                      internal::kHostDescriptionTopic},
          .read = {internal::kParameterRequestTopic}};
}

int CreateKeystore(const std::vector<std::string>& argv) {
  auto arguments = ParseArguments(argv, {});
  if (!arguments.ok()) return Fail(arguments.status());
  if (arguments->help) {
    std::cout << FormatHelp(
        "plexus security create-keystore DIR",
        "Creates a DDS Security keystore in DIR: one certificate authority (identities and\n"
        "permissions), as `ros2 security create_keystore` lays it out; then `plexus security\n"
        "create-enclaves` adds the enclaves of a system.",
        {});
    return kExitOk;
  }
  if (arguments->positionals.size() != 1) {
    return Fail(kExitBadArguments, "create-keystore needs exactly one DIR");
  }
  const std::string& directory = arguments->positionals[0];
  if (Status created = launch::CreateKeystore(directory); !created.ok()) return Fail(created);
  std::cout << "keystore " << directory << ": certificate authority public/ca.cert.pem\n";
  return kExitOk;
}

int CreateEnclaves(const std::vector<std::string>& argv) {
  const std::vector<OptionSpec> options = {kKeystoreOption, kPluginOption};
  auto arguments = ParseArguments(argv, options);
  if (!arguments.ok()) return Fail(arguments.status());
  if (arguments->help) {
    std::cout << FormatHelp(
        "plexus security create-enclaves SYSTEM --keystore DIR",
        "Checks the system file and its graphs, then writes one enclave per process (its\n"
        "enclave=, else its graph's, else /SYSTEM/PROCESS; processes sharing one get the union)\n"
        "and /SYSTEM/tools for the DDS tools: a key, a certificate from the keystore's CA, the\n"
        "governance and permissions allowing to publish the topics its components write and to\n"
        "subscribe to those they read, plus a host's own services; everything else is denied.",
        options);
    return kExitOk;
  }
  if (arguments->positionals.size() != 1) {
    return Fail(kExitBadArguments, "create-enclaves needs exactly one SYSTEM file");
  }
  const std::string keystore = KeystoreOf(*arguments);
  if (keystore.empty()) {
    return Fail(kExitBadArguments, "create-enclaves needs --keystore DIR (or $PLEXUS_KEYSTORE)");
  }
  const std::string& path = arguments->positionals[0];
  internal::PluginCatalog catalog;
  Checked result;
  if (!LoadAndCheckSystem(path, arguments->All("plugin"), std::nullopt, catalog, result)) {
    return kExitFailed;
  }
  const launch::SystemSpec& system = result.loaded.system;
  std::vector<graph::Diagnostic> problems;
  const std::vector<launch::EnclaveGrant> grants =
      launch::DeriveGrants(system, result.checked, HostServices(), problems);
  if (!problems.empty()) {
    ReportProblems(path, problems, catalog);
    return kExitFailed;
  }
  for (const launch::EnclaveGrant& grant : grants) {
    if (Status created = launch::CreateEnclave(keystore, grant, system.domain_id); !created.ok()) {
      return Fail(kExitFailed, "enclave " + Quoted(grant.enclave) + ": " + created.message());
    }
    std::cout << "enclave " << grant.enclave;
    if (!grant.processes.empty()) std::cout << " (" << util::Join(grant.processes) << ")";
    std::cout << ": publishes " << grant.publish.size() << " topics, subscribes to "
              << (grant.subscribe.contains("*") ? std::string("all")
                                                : std::to_string(grant.subscribe.size()))
              << "\n";
  }
  return kExitOk;
}

}  // namespace

int SecurityCommand(const std::vector<std::string>& arguments) {
  if (arguments.empty() || arguments[0] == "--help" || arguments[0] == "-h") {
    std::cout << "Usage: plexus security VERB [arguments]\n\nVerbs: " << util::Join(kSecurityVerbs)
              << "\n`plexus security VERB --help` describes each.\n";
    return arguments.empty() ? kExitBadArguments : kExitOk;
  }
  const std::string& verb = arguments[0];
  const std::vector<std::string> rest(arguments.begin() + 1, arguments.end());
  if (verb == "create-keystore") return CreateKeystore(rest);
  if (verb == "create-enclaves") return CreateEnclaves(rest);
  return Fail(
      kExitBadArguments,
      "unknown verb \"security " + verb + "\"" +
          util::DidYouMean(verb, kSecurityVerbs, "security verbs: " + util::Join(kSecurityVerbs)));
}

}  // namespace plexus::cli
