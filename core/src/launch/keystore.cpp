#include "launch/keystore.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "util/dds_security.h"
#include "util/text_distance.h"

namespace plexus::launch {

namespace {

namespace fs = std::filesystem;
using util::Quoted;

constexpr int kValidDays = 3650;
constexpr const char* kToolsEnclave = "tools";

// Runs `openssl ARGS...`; its error output is the message of a failure.
Status RunOpenssl(const std::vector<std::string>& arguments) {
  std::vector<char*> argv;
  std::string program = "openssl";
  argv.push_back(program.data());
  std::vector<std::string> words = arguments;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  int errors[2];
  if (pipe2(errors, O_CLOEXEC) != 0) return Status::Internal(std::strerror(errno));
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(errors[1], STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    execvp(argv[0], argv.data());
    const char message[] = "openssl is not installed (apt-get install openssl)";
    [[maybe_unused]] auto written = write(STDERR_FILENO, message, sizeof message - 1);
    _exit(127);
  }
  close(errors[1]);
  std::string output;
  char buffer[512];
  for (ssize_t n; (n = read(errors[0], buffer, sizeof buffer)) > 0;) output.append(buffer, n);
  close(errors[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return Status::Ok();
  while (!output.empty() && output.back() == '\n') output.pop_back();
  return Status::Error("openssl " + arguments.front() + " failed: " + output);
}

Status WriteFile(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::trunc);
  file << text;
  file.close();
  if (!file) return Status::Error("could not write " + path);
  return Status::Ok();
}

Status MakeKey(const std::string& path) {
  return RunOpenssl(
      {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out", path});
}

// S/MIME, as Fast DDS reads governance and permissions documents.
Status Sign(const std::string& keystore, const std::string& document, const std::string& signed_) {
  return RunOpenssl({"smime", "-sign", "-text", "-in", document, "-out", signed_, "-signer",
                     keystore + "/public/permissions_ca.cert.pem", "-inkey",
                     keystore + "/private/permissions_ca.key.pem"});
}

std::string Escape(const std::string& text) {
  std::string escaped;
  for (const char c : text) {
    if (c == '&') {
      escaped += "&amp;";
    } else if (c == '<') {
      escaped += "&lt;";
    } else if (c == '>') {
      escaped += "&gt;";
    } else {
      escaped += c;
    }
  }
  return escaped;
}

std::string Domains(std::optional<int> domain, const std::string& indent) {
  if (domain) return indent + "<domains><id>" + std::to_string(*domain) + "</id></domains>\n";
  return indent + "<domains><id_range><min>0</min><max>232</max></id_range></domains>\n";
}

std::string Topics(const char* element, const std::set<std::string>& topics) {
  if (topics.empty()) return "";
  std::string text = "        <" + std::string(element) + ">\n          <topics>\n";
  for (const std::string& topic : topics) {
    text += "            <topic>" + Escape(topic) + "</topic>\n";
  }
  return text + "          </topics>\n        </" + element + ">\n";
}

// "2026-12-25T14:52:30" in UTC, `days` from now.
std::string UtcTime(int days) {
  const auto when = std::chrono::system_clock::now() + std::chrono::hours(24) * days;
  const std::time_t seconds = std::chrono::system_clock::to_time_t(when);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  return text;
}

// openssl -subj text: '/' separates its fields, so the enclave's own are escaped.
std::string SubjectOption(const std::string& enclave) {
  std::string text = "/CN=";
  for (const char c : enclave) {
    if (c == '/') text += '\\';
    text += c;
  }
  return text;
}

// The process' part of its graph: every component, or those on its host.
bool RunsIn(const CheckedProcess& process, const std::string& component) {
  if (process.spec->host.empty()) return true;
  for (const graph::ComponentSpec& spec : process.loaded.graph.components) {
    if (spec.name == component) return spec.host == process.spec->host;
  }
  return false;
}

}  // namespace

std::string EnclaveOf(const SystemSpec& system, const CheckedProcess& process) {
  if (!process.spec->enclave.empty()) return process.spec->enclave;
  if (!process.loaded.graph.enclave.empty()) return process.loaded.graph.enclave;
  return "/" + system.name + "/" + process.spec->name;
}

std::vector<EnclaveGrant> DeriveGrants(const SystemSpec& system, const CheckedSystem& checked,
                                       const HostServiceTopics& services,
                                       std::vector<Diagnostic>& errors) {
  std::map<std::string, EnclaveGrant> grants;
  for (const auto& process : checked.processes) {
    const std::string enclave = EnclaveOf(system, *process);
    if (std::string problem = internal::CheckEnclaveName(enclave); !problem.empty()) {
      const bool own = !process->spec->enclave.empty();
      errors.push_back({own ? process->spec->enclave_where : process->loaded.graph.enclave_where,
                        "process " + Quoted(process->spec->name) + ": " + problem});
      continue;
    }
    EnclaveGrant& grant = grants[enclave];
    grant.enclave = enclave;
    grant.processes.push_back(process->spec->name);
    grant.publish.insert(services.written.begin(), services.written.end());
    grant.subscribe.insert(services.read.begin(), services.read.end());
    if (!process->validation.graph) continue;
    for (const graph::ResolvedTopic& topic : process->validation.graph->topics) {
      if (!topic.exported) continue;
      if (topic.writer && RunsIn(*process, topic.writer->component)) {
        grant.publish.insert(topic.name);
      }
      for (const graph::Endpoint& reader : topic.readers) {
        if (RunsIn(*process, reader.component)) grant.subscribe.insert(topic.name);
      }
    }
  }
  const std::string tools = "/" + system.name + "/" + kToolsEnclave;
  if (!grants.contains(tools) && internal::CheckEnclaveName(tools).empty()) {
    EnclaveGrant& grant = grants[tools];
    grant.enclave = tools;
    // The tools read anything and ask hosts for parameters (what hosts read).
    grant.publish.insert(services.read.begin(), services.read.end());
    grant.subscribe = {"*"};
  }
  std::vector<EnclaveGrant> result;
  for (auto& [name, grant] : grants) result.push_back(std::move(grant));
  return result;
}

std::string GovernanceXml(std::optional<int> domain) {
  // Nobody unauthenticated joins; discovery, liveliness and every message are protected, each
  // topic's data and metadata encrypted, and every reader and writer checked against the
  // permissions of its participant.
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n" +
         Domains(domain, "      ") +
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string PermissionsXml(const EnclaveGrant& grant, std::optional<int> domain) {
  // The subject as Fast DDS 2.9 compares it: CN first.
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
         "    <grant name=\"" +
         Escape(grant.enclave) +
         "\">\n"
         "      <subject_name>CN=" +
         Escape(grant.enclave) +
         "</subject_name>\n"
         "      <validity><not_before>" +
         UtcTime(-1) + "</not_before><not_after>" + UtcTime(kValidDays) +
         "</not_after></validity>\n"
         "      <allow_rule>\n" +
         Domains(domain, "        ") + Topics("publish", grant.publish) +
         Topics("subscribe", grant.subscribe) +
         "      </allow_rule>\n"
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

Status CreateKeystore(const std::string& directory) {
  if (fs::exists(directory + "/public/ca.cert.pem")) {
    return Status::FailedPrecondition(directory +
                                      " already holds a keystore; its enclaves would no longer "
                                      "be trusted by a new CA: remove it, or choose another");
  }
  std::error_code error;
  for (const char* sub : {"public", "private", "enclaves"}) {
    fs::create_directories(directory + "/" + sub, error);
    if (error)
      return Status::Error("could not create " + directory + "/" + sub + ": " + error.message());
  }
  fs::permissions(directory + "/private", fs::perms::owner_all, error);
  const std::string key = directory + "/private/ca.key.pem";
  const std::string cert = directory + "/public/ca.cert.pem";
  PLEXUS_RETURN_IF_ERROR(MakeKey(key));
  PLEXUS_RETURN_IF_ERROR(
      RunOpenssl({"req", "-x509", "-new", "-sha256", "-days", std::to_string(kValidDays), "-key",
                  key, "-subj", "/CN=plexus keystore CA", "-out", cert}));
  // One CA for identities and permissions, under both names, as `ros2 security` does.
  for (const char* role : {"identity_ca", "permissions_ca"}) {
    fs::create_symlink("ca.cert.pem", directory + "/public/" + role + ".cert.pem", error);
    if (!error)
      fs::create_symlink("ca.key.pem", directory + "/private/" + role + ".key.pem", error);
    if (error)
      return Status::Error("could not link the " + std::string(role) + ": " + error.message());
  }
  const std::string governance = directory + "/enclaves/governance.xml";
  PLEXUS_RETURN_IF_ERROR(WriteFile(governance, GovernanceXml(std::nullopt)));
  return Sign(directory, governance, directory + "/enclaves/governance.p7s");
}

Status CreateEnclave(const std::string& keystore, const EnclaveGrant& grant,
                     std::optional<int> domain) {
  if (!fs::exists(keystore + "/private/ca.key.pem")) {
    return Status::NotFound(keystore +
                            " is no keystore (no private/ca.key.pem); `plexus security "
                            "create-keystore DIR` makes one");
  }
  const std::string directory = internal::EnclaveDirectory(keystore, grant.enclave);
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) return Status::Error("could not create " + directory + ": " + error.message());
  const std::string request = directory + "/cert.csr";
  PLEXUS_RETURN_IF_ERROR(MakeKey(directory + "/key.pem"));
  PLEXUS_RETURN_IF_ERROR(RunOpenssl({"req", "-new", "-key", directory + "/key.pem", "-subj",
                                     SubjectOption(grant.enclave), "-out", request}));
  PLEXUS_RETURN_IF_ERROR(
      RunOpenssl({"x509", "-req", "-sha256", "-days", std::to_string(kValidDays), "-in", request,
                  "-CA", keystore + "/public/identity_ca.cert.pem", "-CAkey",
                  keystore + "/private/identity_ca.key.pem", "-CAcreateserial", "-CAserial",
                  keystore + "/private/ca.srl", "-out", directory + "/cert.pem"}));
  fs::remove(request, error);
  for (const char* ca : {"identity_ca.cert.pem", "permissions_ca.cert.pem"}) {
    fs::copy_file(keystore + "/public/" + ca, directory + "/" + ca,
                  fs::copy_options::overwrite_existing, error);
    if (error) return Status::Error("could not copy " + std::string(ca) + ": " + error.message());
  }
  // The governance is signed again for the system's domain, the same for every enclave.
  const std::string governance = directory + "/governance.xml";
  PLEXUS_RETURN_IF_ERROR(WriteFile(governance, GovernanceXml(domain)));
  PLEXUS_RETURN_IF_ERROR(Sign(keystore, governance, directory + "/governance.p7s"));
  const std::string permissions = directory + "/permissions.xml";
  PLEXUS_RETURN_IF_ERROR(WriteFile(permissions, PermissionsXml(grant, domain)));
  return Sign(keystore, permissions, directory + "/permissions.p7s");
}

}  // namespace plexus::launch
