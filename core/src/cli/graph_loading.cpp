#include "cli/graph_loading.h"

#include <cstdlib>
#include <iostream>

#include "log_service.h"

namespace plexus::cli {

const OptionSpec kPluginOption{"plugin", "NAME|PATH",
                               "load this plugin besides those on the search path", true};
const OptionSpec kSetOption{"set", "COMPONENT.PARAM=VALUE", "override a parameter", true};

const OptionSpec kKeystoreOption{
    "keystore", "DIR", "the DDS Security keystore of --enclave (default: $PLEXUS_KEYSTORE)"};
const OptionSpec kEnclaveOption{"enclave", "PATH",
                                "run secured with DDS Security, as this enclave of the keystore"};

std::string KeystoreOf(const ParsedArguments& arguments) {
  if (auto keystore = arguments.Value(kKeystoreOption.name)) return *keystore;
  const char* variable = std::getenv("PLEXUS_KEYSTORE");
  return variable == nullptr ? "" : variable;
}

Result<internal::SecuritySpec> ReadSecurity(const ParsedArguments& arguments,
                                            const std::string& enclave,
                                            const graph::SourceLocation& where) {
  internal::SecuritySpec security{.keystore = KeystoreOf(arguments), .enclave = enclave};
  std::string origin = where.ToString() + ": enclave=";
  if (auto given = arguments.Value(kEnclaveOption.name)) {
    security.enclave = *given;
    origin = "--enclave";
  }
  if (std::string problem = internal::CheckSecurity(security); !problem.empty()) {
    return Status::InvalidArgument(origin + ": " + problem);
  }
  return security;
}

int Fail(int code, const std::string& reason) {
  internal::LogService::Flush();
  std::cerr << "plexus: " << reason << "\n";
  return code;
}

int Fail(const Status& status) { return Fail(ExitCodeFor(status), status.message()); }

Status LoadPlugins(const ParsedArguments& arguments, internal::PluginCatalog& catalog) {
  catalog.LoadAll();
  for (const std::string& plugin : arguments.All("plugin")) {
    PLEXUS_RETURN_IF_ERROR(catalog.Load(plugin));
  }
  return Status::Ok();
}

void ReportProblems(const std::string& path, const std::vector<graph::Diagnostic>& problems,
                    const internal::PluginCatalog& catalog) {
  if (problems.empty()) return;
  for (const graph::Diagnostic& problem : problems) std::cerr << problem.ToString() << "\n";
  for (const std::string& refusal : catalog.problems()) {
    std::cerr << "note: plugin refused: " << refusal << "\n";
  }
  std::cerr << "plexus: " << path << ": " << problems.size() << " error"
            << (problems.size() == 1 ? "" : "s") << ", nothing was run\n";
}

Result<std::filesystem::path> CreateRunDirectory(const std::string& graph_path, std::time_t now) {
  namespace fs = std::filesystem;
  // The XDG base directory spec: a relative XDG_STATE_HOME is invalid and ignored.
  fs::path state;
  if (const char* xdg = std::getenv("XDG_STATE_HOME");
      xdg != nullptr && fs::path(xdg).is_absolute()) {
    state = xdg;
  } else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    state = fs::path(home) / ".local" / "state";
  } else {
    return Status::FailedPrecondition(
        "neither XDG_STATE_HOME nor HOME is set, so a run has no default output directory; "
        "give --output-dir DIR");
  }
  const fs::path runs = state / "plexus" / "runs";
  std::error_code error;
  fs::create_directories(runs, error);
  if (error)
    return Status::FailedPrecondition("cannot create " + runs.string() + ": " + error.message());
  std::tm local{};
  localtime_r(&now, &local);
  char timestamp[32];
  std::strftime(timestamp, sizeof timestamp, "%Y%m%d-%H%M%S", &local);
  const std::string base = fs::path(graph_path).stem().string() + "-" + timestamp;
  for (int attempt = 1;; ++attempt) {
    const fs::path directory = runs / (attempt == 1 ? base : base + "-" + std::to_string(attempt));
    // create_directory is atomic: two runs in the same second never share one.
    if (fs::create_directory(directory, error)) return directory;
    if (error)
      return Status::FailedPrecondition("cannot create " + directory.string() + ": " +
                                        error.message());
  }
}

}  // namespace plexus::cli
