// `plexus launch SYSTEM` and `plexus check SYSTEM`: the system file (core/src/launch/) checked
// whole, its graphs and the topics between them, before anything starts; then the local
// processes run as `plexus run` children of this same executable (launch/launcher.h).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "cli/graph_loading.h"
#include "cli/system_loading.h"
#include "launch/keystore.h"
#include "launch/launcher.h"
#include "launch/system_check.h"
#include "launch/system_xml.h"
#include "runtime/plugin_loader.h"
#include "util/text_distance.h"
#include "util/text_file.h"

namespace plexus::cli {

using internal::PluginCatalog;
using util::Join;
using util::Quoted;

bool LoadAndCheckSystem(const std::string& path, const std::vector<std::string>& plugins,
                        std::optional<int> domain, PluginCatalog& catalog, Checked& result) {
  result.loaded = launch::LoadSystemFile(path);
  if (domain) result.loaded.system.domain_id = domain;
  std::vector<graph::Diagnostic> problems = result.loaded.errors;
  // The graphs are checked once the system file itself is sound (a graph file named wrong
  // would otherwise be reported twice).
  if (problems.empty()) {
    catalog.LoadAll();
    std::vector<std::string> wanted = plugins;
    for (const launch::ProcessSpec& process : result.loaded.system.processes) {
      std::vector<std::string> words;
      for (const launch::ArgumentSpec& arg : process.args) words.push_back(arg.value);
      const RunArguments run = CheckRunArguments(words);
      wanted.insert(wanted.end(), run.plugins.begin(), run.plugins.end());
    }
    for (const std::string& plugin : wanted) {
      if (Status loaded = catalog.Load(plugin); !loaded.ok()) {
        problems.push_back({{path, 0}, loaded.message()});
      }
    }
    result.checked = launch::CheckSystem(
        result.loaded.system, catalog, [](const std::vector<std::string>& words) {
          RunArguments run = CheckRunArguments(words);
          return launch::ProcessArguments{
              .problem = run.problem, .overrides = std::move(run.overrides), .dds = run.dds};
        });
    problems.insert(problems.end(), result.checked.errors.begin(), result.checked.errors.end());
  }
  ReportProblems(path, problems, catalog);
  return problems.empty();
}

namespace {

std::string Hostname() {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

// The machine whose processes run here: --machine, else the one named as this computer; empty
// when the system names no machines (then all run here). kInvalidArgument otherwise.
Result<std::string> LocalMachine(const launch::SystemSpec& system,
                                 const std::optional<std::string>& chosen) {
  std::vector<std::string> names;
  for (const launch::MachineSpec& machine : system.machines) names.push_back(machine.name);
  if (names.empty()) {
    if (chosen) {
      return Status::InvalidArgument("--machine " + *chosen + ": " + system.file +
                                     " declares no machines; every process runs here");
    }
    return std::string();
  }
  const std::string wanted = chosen.value_or(Hostname());
  if (std::find(names.begin(), names.end(), wanted) != names.end()) return wanted;
  if (chosen) {
    return Status::InvalidArgument("--machine " + Quoted(wanted) + " is not a machine of " +
                                   system.file +
                                   util::DidYouMean(wanted, names, "its machines: " + Join(names)));
  }
  return Status::InvalidArgument("this computer's hostname " + Quoted(wanted) +
                                 " names none of the machines of " + system.file + " (" +
                                 Join(names) + "); give --machine NAME");
}

std::string Describe(const launch::CheckedProcess& process) {
  const launch::ProcessSpec& spec = *process.spec;
  std::string text = "  process " + Quoted(spec.name);
  if (!spec.machine.empty()) text += " on machine " + Quoted(spec.machine);
  text += ": plexus " + Join(process.run_arguments, " ") + "\n    restart " +
          launch::RestartPolicyName(spec.restart);
  if (spec.restart != launch::RestartPolicy::kNever) {
    text += " (at most " + std::to_string(spec.max_restarts) + ", after " +
            FormatParameterValue(static_cast<double>(spec.restart_delay_ns) / 1e6) + " ms)";
  }
  return text + ", stop timeout " +
         FormatParameterValue(static_cast<double>(spec.stop_timeout_ns) / 1e6) + " ms\n";
}

}  // namespace

bool IsSystemFile(const std::string& path) {
  const Result<std::string> text =
      internal::ReadTextFile(path, internal::kMaxTextFileBytes, "system files");
  return text.ok() && launch::IsSystemText(*text);
}

int CheckSystemCommand(const std::string& path, const std::vector<std::string>& plugins) {
  PluginCatalog catalog;
  Checked result;
  if (!LoadAndCheckSystem(path, plugins, std::nullopt, catalog, result)) return kExitFailed;
  const launch::SystemSpec& system = result.loaded.system;
  std::cout << "system " << Quoted(system.name) << ": " << system.processes.size() << " process"
            << (system.processes.size() == 1 ? "" : "es");
  if (!system.machines.empty()) {
    std::cout << " on " << system.machines.size() << " machine"
              << (system.machines.size() == 1 ? "" : "s");
  }
  if (system.domain_id) std::cout << ", DDS domain " << *system.domain_id;
  std::cout << "\n";
  for (const launch::MachineSpec& machine : system.machines) {
    std::cout << "  machine " << Quoted(machine.name) << " at " << machine.address << "\n";
  }
  for (const auto& process : result.checked.processes) std::cout << Describe(*process);
  return kExitOk;
}

int LaunchCommand(const std::vector<std::string>& argv) {
  const std::vector<OptionSpec> options = {
      {"machine", "NAME",
       "run the processes of this machine (default: the one named as this computer's hostname)"},
      {"domain", "N", "DDS domain id of every process, instead of the system's domain="},
      kKeystoreOption,
      kPluginOption};
  auto arguments = ParseArguments(argv, options);
  if (!arguments.ok()) return Fail(arguments.status());
  if (arguments->help) {
    std::cout << FormatHelp(
        "plexus launch SYSTEM [options]",
        "Checks a system file and every graph it names (as plexus check does), then starts the\n"
        "processes of this machine in file order as `plexus run` children, their output prefixed\n"
        "with their names; restarts them per their restart policy; on SIGINT or SIGTERM stops "
        "them\n"
        "in reverse order (SIGINT, then SIGKILL after stop_timeout_ms). A process that fails for\n"
        "good stops the others. Exit code: 0 when every process ended cleanly, 1 when the system\n"
        "does not check (nothing was started), 3 for bad arguments, 10 + N when the N-th process\n"
        "of the file failed first (at most 125); the last line names it (docs/deployment.md).\n"
        "With a keystore (--keystore, else $PLEXUS_KEYSTORE) every process runs secured in its\n"
        "enclave (`plexus security create-enclaves` makes them).",
        options);
    return kExitOk;
  }
  if (arguments->positionals.size() != 1) {
    return Fail(kExitBadArguments,
                "launch needs exactly one SYSTEM file (see plexus launch --help)");
  }
  const std::string& path = arguments->positionals[0];
  std::optional<int> domain;
  if (arguments->Has("domain")) {
    auto resolved = ResolveDomainId(*arguments);
    if (!resolved.ok()) return Fail(resolved.status());
    domain = *resolved;
  }
  PluginCatalog catalog;
  Checked result;
  if (!LoadAndCheckSystem(path, arguments->All("plugin"), domain, catalog, result)) {
    return kExitFailed;
  }
  auto machine = LocalMachine(result.loaded.system, arguments->Value("machine"));
  if (!machine.ok()) return Fail(machine.status());
  // Absolute: a process may run in another directory.
  std::string keystore = KeystoreOf(*arguments);
  if (!keystore.empty()) keystore = std::filesystem::absolute(keystore).string();

  std::error_code failed;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe", failed).string();
  if (failed) return Fail(kExitFailed, "cannot find this executable: " + failed.message());
  std::vector<launch::LaunchPlan> plans;
  for (const auto& process : result.checked.processes) {
    const launch::ProcessSpec& spec = *process->spec;
    if (!machine->empty() && spec.machine != *machine) {
      std::fprintf(stderr, "plexus launch: skipping \"%s\": it runs on machine \"%s\"\n",
                   spec.name.c_str(), spec.machine.c_str());
      continue;
    }
    launch::LaunchPlan plan{.name = spec.name,
                            .argv = {self},
                            .restart = spec.restart,
                            .max_restarts = spec.max_restarts,
                            .restart_delay_ns = spec.restart_delay_ns,
                            .stop_timeout_ns = spec.stop_timeout_ns};
    plan.argv.insert(plan.argv.end(), process->run_arguments.begin(), process->run_arguments.end());
    const std::string enclave = launch::EnclaveOf(result.loaded.system, *process);
    if (!keystore.empty()) {
      plan.argv.insert(plan.argv.end(), {"--keystore", keystore, "--enclave", enclave});
    } else if (!spec.enclave.empty()) {
      return Fail(kExitBadArguments,
                  spec.enclave_where.ToString() + ": process " + Quoted(spec.name) +
                      " runs in enclave " + Quoted(enclave) +
                      ", which needs a keystore: give --keystore DIR or set $PLEXUS_KEYSTORE");
    }
    plans.push_back(std::move(plan));
  }
  if (plans.empty()) {
    return Fail(kExitFailed, "no process of " + path + " runs on machine \"" + *machine + "\"");
  }
  return launch::RunProcesses(plans, {.colour = isatty(STDOUT_FILENO) != 0});
}

}  // namespace plexus::cli
