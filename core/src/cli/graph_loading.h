// What the verbs that load graphs share (run, check, plugins, test): the --plugin and --set
// options, loading plugins, reporting problems the same way, and where a run writes its files.
#pragma once

#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/arguments.h"
#include "graph/graph_spec.h"
#include "runtime/plugin_loader.h"

namespace plexus::cli {

extern const OptionSpec kPluginOption;
extern const OptionSpec kSetOption;
// DDS Security (util/dds_security.h), taken by run, launch and the DDS tools.
extern const OptionSpec kKeystoreOption;
extern const OptionSpec kEnclaveOption;

// --keystore, else $PLEXUS_KEYSTORE, else "".
std::string KeystoreOf(const ParsedArguments& arguments);
// The participant's security: --enclave, else `enclave` (a graph's enclave=, `where` its place),
// else none; with KeystoreOf. Checked (CheckSecurity): kInvalidArgument naming where the enclave
// was given and what is missing, before any participant exists.
Result<internal::SecuritySpec> ReadSecurity(const ParsedArguments& arguments,
                                            const std::string& enclave = "",
                                            const graph::SourceLocation& where = {});

// Flushes the log, prints "plexus: <reason>" on stderr and returns `code`.
int Fail(int code, const std::string& reason);
// The same with the status' message, returning ExitCodeFor(status).
int Fail(const Status& status);

// Loads the search path and any --plugin; the refusal of a --plugin otherwise.
Status LoadPlugins(const ParsedArguments& arguments, internal::PluginCatalog& catalog);

// Prints every problem with its file:line, then the plugins the catalog refused (a missing type
// is often one of them) and "plexus: <path>: N errors, nothing was run". Nothing when `problems`
// is empty.
void ReportProblems(const std::string& path, const std::vector<graph::Diagnostic>& problems,
                    const internal::PluginCatalog& catalog);

// Where `plexus run` without --output-dir puts what its components write (recorders, traces):
// a new directory per run, ${XDG_STATE_HOME:-$HOME/.local/state}/plexus/runs/GRAPH-TIMESTAMP
// (GRAPH the file's name without .xml; TIMESTAMP local, "20261224-181909", then "-2", "-3"...
// for runs started in the same second), created with its parents. Never the working tree: a run
// from the repository would otherwise leave its CSV files there. kFailedPrecondition naming the
// directory and the reason, or saying that neither variable is set.
Result<std::filesystem::path> CreateRunDirectory(const std::string& graph_path, std::time_t now);

}  // namespace plexus::cli
