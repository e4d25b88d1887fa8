#include "cli/commands.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "cli/arguments.h"
#include "cli/component_docs.h"
#include "cli/graph_loading.h"
#include "cli/supervisor.h"
#include "graph/graph_xml.h"
#include "graph/validator.h"
#include "log_service.h"
#include "runtime/host.h"
#include "runtime/plugin_loader.h"

namespace plexus::cli {

namespace {

using internal::PluginCatalog;

struct CheckedGraph {
  graph::LoadedGraph loaded;
  graph::ValidationResult validation;
};

const OptionSpec kHostOption{
    "host", "NAME", "only the components the graph places on this <host>; the rest over DDS"};

// Loads, overrides and validates a graph, and with --host narrows it to that host's part, checked
// again on its own; prints every problem; false if there was any.
bool LoadAndCheck(const std::string& path, const ParsedArguments& arguments,
                  const PluginCatalog& catalog, CheckedGraph& checked) {
  checked.loaded = graph::LoadGraphFile(path);
  graph::ApplyOverrides(arguments.All("set"), checked.loaded);
  if (checked.loaded.errors.empty()) {
    checked.validation = graph::ValidateGraph(checked.loaded.graph, catalog);
  }
  std::vector<graph::Diagnostic> problems = checked.loaded.errors;
  problems.insert(problems.end(), checked.validation.errors.begin(),
                  checked.validation.errors.end());
  ReportProblems(path, problems, catalog);
  const auto host = arguments.Value("host");
  if (!problems.empty() || !host) return problems.empty();
  if (Status selected = graph::SelectHost(checked.loaded.graph, *host); !selected.ok()) {
    Fail(selected);
    return false;
  }
  checked.validation = graph::ValidateGraph(checked.loaded.graph, catalog);
  ReportProblems(path, checked.validation.errors, catalog);
  return checked.validation.errors.empty();
}

std::atomic<internal::Host*> signalled_host{nullptr};
std::atomic<int> stop_signals{0};

// The first SIGINT, SIGTERM or SIGHUP stops the run (components are deactivated, safe values
// written); a second one ends the process at once, whatever the host is doing.
void OnStopSignal(int) {
  const int saved_errno = errno;  // the interrupted code may be about to read it
  if (stop_signals.fetch_add(1) > 0) {
    constexpr char kMessage[] = "plexus: second interrupt: exiting at once\n";
    [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    _exit(130);
  }
  if (internal::Host* host = signalled_host.load()) host->Stop();
  errno = saved_errno;
}

// The supervisor process ended (it was killed: it ends only after the host otherwise): the run
// stops in order, as on a first Ctrl-C, since nothing would publish the safe values after a
// crash now. Not counted as an interrupt, since it may come several times (cli/supervisor.h).
std::atomic<bool> supervisor_gone_said{false};
void OnSupervisorGone(int) {
  const int saved_errno = errno;
  if (!supervisor_gone_said.exchange(true)) {
    constexpr char kMessage[] = "plexus: the supervisor process ended; stopping the run\n";
    [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  }
  if (internal::Host* host = signalled_host.load()) host->Stop();
  errno = saved_errno;
}

std::string FormatDuration(std::uint64_t ns) {
  char text[32];
  if (ns < 10'000)
    std::snprintf(text, sizeof text, "%llu ns", static_cast<unsigned long long>(ns));
  else if (ns < 10'000'000)
    std::snprintf(text, sizeof text, "%.1f us", ns / 1e3);
  else
    std::snprintf(text, sizeof text, "%.1f ms", ns / 1e6);
  return text;
}

std::vector<OptionSpec> RunOptionSpecs() {
  return {
      {"sim", "", "lockstep simulated time: one thread, as fast as possible, deterministic"},
      {"rate", "FACTOR",
       "with --sim: pace simulated time at FACTOR times real time (10: ten times faster)"},
      {"duration", "SECONDS", "stop after this much graph time (default: until SIGINT/SIGTERM)"},
      {"domain", "N", "DDS domain id (default: the graph's, else $PLEXUS_DOMAIN, else 0)"},
      kSetOption,
      kHostOption,
      {"seed", "N", "seed for components' randomness (default: the graph's, else 0)"},
      {"output-dir", "DIR",
       "where components write files (default: a new directory per run under "
       "$XDG_STATE_HOME/plexus/runs)"},
      {"no-dds", "", "in-process only: no DDS participant, nothing visible to other processes"},
      {"statistics", "", "publish Fast DDS statistics topics (for Fast DDS Monitor)"},
      {"no-supervisor", "",
       "no supervisor process: nobody publishes the safe values if this process dies"},
      kEnclaveOption,
      kKeystoreOption,
      kPluginOption};
}

// The options of `plexus run` that need no graph, checked before any plugin loads;
// kInvalidArgument naming a bad one.
Result<internal::RunOptions> ParseRunOptions(const ParsedArguments& arguments) {
  internal::RunOptions run_options;
  run_options.mode =
      arguments.Has("sim") ? internal::ClockMode::kSimulated : internal::ClockMode::kWall;
  if (auto duration = arguments.Value("duration")) {
    auto seconds = ParseDouble(*duration);
    if (!seconds || *seconds <= 0) {
      return Status::InvalidArgument("--duration needs a positive number of seconds, not \"" +
                                     *duration + "\"");
    }
    run_options.duration_ns = SecondsToNs(*seconds);
  }
  if (auto rate = arguments.Value("rate")) {
    auto factor = ParseDouble(*rate);
    if (!factor || !(*factor > 0) || *factor > 1e6) {
      return Status::InvalidArgument("--rate needs a real-time factor in (0, 1e6], not \"" + *rate +
                                     "\"");
    }
    if (run_options.mode != internal::ClockMode::kSimulated) {
      return Status::InvalidArgument(
          "--rate paces simulated time and needs --sim; a wall-clock run is real time");
    }
    run_options.real_time_factor = *factor;
  }
  run_options.dds = !arguments.Has("no-dds");
  if (arguments.Has("host") && run_options.mode == internal::ClockMode::kSimulated) {
    // docs/deployment.md, "Placing components on hosts": a lockstep across processes would wait
    // for a DDS round trip every tick, and the determinism would hang on every process's timing.
    return Status::InvalidArgument(
        "--sim cannot run with --host: lockstep simulated time stays inside one process, whose "
        "single thread steps every component of a tick in data order; run the whole graph "
        "without --host to simulate it (docs/deployment.md, \"Placing components on hosts\")");
  }
  if (arguments.Has("host") && !run_options.dds) {
    return Status::InvalidArgument(
        "--no-dds cannot run with --host: the host's part reaches the others only over DDS");
  }
  run_options.statistics = arguments.Has("statistics");
  return run_options;
}

// --seed, else the graph's, else 0; kInvalidArgument for a bad --seed.
Result<std::uint64_t> ResolveSeed(const ParsedArguments& arguments, const graph::GraphSpec& graph) {
  auto seed = arguments.Value("seed");
  if (!seed) return graph.seed.value_or(0);
  auto value = ParseInteger(*seed);
  if (!value || *value < 0) {
    return Status::InvalidArgument("--seed needs a non-negative integer, not \"" + *seed + "\"");
  }
  return static_cast<std::uint64_t>(*value);
}

// Ctrl-C during a slow start (a device that takes its time to open) ends the run too; so does
// the supervisor's end, if there is one.
void InstallRunSignals(internal::Host& host, const Supervisor* supervisor) {
  signalled_host = &host;
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);
  if (supervisor != nullptr) {
    struct sigaction gone {};
    gone.sa_handler = OnSupervisorGone;
    sigemptyset(&gone.sa_mask);
    sigaction(kSupervisorGoneSignal, &gone, nullptr);
    if (supervisor->SupervisorGone()) OnSupervisorGone(kSupervisorGoneSignal);
  }
}

// What ran, one line per component with the state it ended the run in; every fault named.
// `run_wall_seconds`: how long Host::Run() took by the wall (start and shutdown excluded).
int ReportRun(const graph::GraphSpec& graph, const internal::RunOptions& run_options,
              const internal::ExecutorReport& report, double run_wall_seconds,
              const internal::Host& host,
              const std::vector<internal::LifecycleState>& final_states) {
  const double graph_seconds = NsToSeconds(report.end_ns - report.start_ns);
  // A lockstep run says how much faster than real time it ran.
  char pace[64] = "";
  if (run_options.mode == internal::ClockMode::kSimulated && run_wall_seconds > 0) {
    std::snprintf(pace, sizeof pace, " in %.3f s (%.0fx real time)", run_wall_seconds,
                  graph_seconds / run_wall_seconds);
  }
  std::printf("ran graph \"%s\" for %.3f s of %s time%s: %llu ticks, %llu steps, %llu overruns\n",
              graph.name.c_str(), graph_seconds,
              run_options.mode == internal::ClockMode::kSimulated ? "simulated" : "wall-clock",
              pace, static_cast<unsigned long long>(report.ticks),
              static_cast<unsigned long long>(report.steps),
              static_cast<unsigned long long>(report.overruns));
  if (report.finished_by != nullptr) {
    std::printf("  the run ended when component \"%s\" (%s) finished its work\n",
                report.finished_by->name().c_str(), report.finished_by->type_name().c_str());
  }
  std::printf("  %-24s %-24s %10s %10s %10s %9s %11s  %s\n", "component", "type", "steps", "last",
              "max", "overruns", "over budget", "state");
  // Faults of the run and of the shutdown (a Deactivate() that threw) alike.
  std::vector<const internal::ComponentInstance*> faulted;
  for (std::size_t i = 0; i < host.instances().size(); ++i) {
    const auto& instance = host.instances()[i];
    const auto& statistics = instance->statistics();
    if (instance->fault() != nullptr) faulted.push_back(instance.get());
    std::printf("  %-24s %-24s %10llu %10s %10s %9llu %11llu  %s\n", instance->name().c_str(),
                instance->type_name().c_str(),
                static_cast<unsigned long long>(statistics.step_count.load()),
                FormatDuration(statistics.last_step_ns.load()).c_str(),
                FormatDuration(statistics.max_step_ns.load()).c_str(),
                static_cast<unsigned long long>(statistics.overruns.load()),
                static_cast<unsigned long long>(statistics.over_budget.load()),
                internal::LifecycleStateName(final_states[i]));
  }
  // The host names every fault itself: the component's own log may have said nothing.
  for (const internal::ComponentInstance* instance : faulted) {
    std::fprintf(stderr, "plexus: %s\n", instance->DescribeFault().c_str());
  }
  if (!faulted.empty()) {
    return Fail(kExitFailed, faulted.size() == 1
                                 ? "a component faulted"
                                 : std::to_string(faulted.size()) + " components faulted");
  }
  return kExitOk;
}

// Runs a checked graph to its end: the supervisor, the host's start, run and shutdown.
int RunGraph(const CheckedGraph& checked, const PluginCatalog& catalog,
             const ParsedArguments& arguments, internal::RunOptions run_options) {
  const graph::GraphSpec& graph = checked.loaded.graph;
  // With DDS, a supervisor process covers what this one cannot survive (cli/supervisor.h).
  std::unique_ptr<Supervisor> supervisor;
  if (run_options.dds && !arguments.Has("no-supervisor")) {
    auto prepared = Supervisor::Prepare(graph, *checked.validation.graph, catalog,
                                        run_options.domain_id, run_options.security);
    if (!prepared.ok()) return Fail(kExitFailed, prepared.message());
    if (!(*prepared)->empty()) {
      supervisor = std::move(*prepared);
      if (const int code = supervisor->ForkAndSupervise(); code >= 0) return code;
      run_options.step_record = supervisor->step_record();
    }
  }
  // Every way out of here below is orderly: what ran has written its safe values itself.
  struct OrderlyEnd {
    Supervisor* supervisor;
    ~OrderlyEnd() {
      if (supervisor != nullptr) supervisor->SetPhase(HostPhase::kShutDown);
    }
  } orderly_end{supervisor.get()};

  internal::LogService::Start();
  auto created = internal::Host::Create(graph, *checked.validation.graph, catalog, run_options);
  if (!created.ok()) {
    internal::LogService::Stop();
    return Fail(run_options.dds ? kExitDdsError : kExitFailed, created.message());
  }
  std::unique_ptr<internal::Host> host = std::move(*created);
  InstallRunSignals(*host, supervisor.get());
  if (Status status = host->Start(); !status.ok()) {
    internal::LogService::Stop();
    return Fail(kExitFailed, status.message());
  }

  if (supervisor) supervisor->SetPhase(HostPhase::kRunning);
  const auto run_started = std::chrono::steady_clock::now();
  const internal::RunReport run = host->Run();
  const double run_wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - run_started).count();
  std::vector<internal::LifecycleState> final_states;  // as the run ended, before shutdown
  for (const auto& instance : host->instances()) final_states.push_back(instance->state());
  if (supervisor) supervisor->SetPhase(HostPhase::kShuttingDown);
  host->Shutdown();
  signalled_host = nullptr;
  internal::LogService::Stop();
  return ReportRun(graph, run_options, run.executor, run_wall_seconds, *host, final_states);
}

}  // namespace

RunArguments CheckRunArguments(const std::vector<std::string>& words) {
  RunArguments checked;
  auto arguments = ParseArguments(words, RunOptionSpecs());
  if (!arguments.ok()) {
    checked.problem = arguments.message();
  } else if (arguments->help) {
    checked.problem = "--help runs nothing";
  } else if (!arguments->positionals.empty()) {
    checked.problem =
        "\"" + arguments->positionals[0] + "\" is not an option; the graph is the process' graph=";
  } else if (auto options = ParseRunOptions(*arguments); !options.ok()) {
    checked.problem = options.message();
  } else if (auto domain = ResolveDomainId(*arguments); !domain.ok()) {
    checked.problem = domain.message();
  } else if (auto seed = ResolveSeed(*arguments, {}); !seed.ok()) {
    checked.problem = seed.message();
  } else {
    checked.overrides = arguments->All("set");
    checked.plugins = arguments->All("plugin");
    checked.dds = options->dds;
  }
  return checked;
}

int RunCommand(const std::vector<std::string>& argv) {
  const std::vector<OptionSpec> options = RunOptionSpecs();
  auto arguments = ParseArguments(argv, options);
  if (!arguments.ok()) return Fail(arguments.status());
  if (arguments->help) {
    std::cout << FormatHelp("plexus run GRAPH [options]",
                            "Loads, checks and runs a graph until --duration elapses or the "
                            "process gets SIGINT or SIGTERM,\nthen deactivates and cleans up "
                            "every component in reverse order and prints what ran.",
                            options);
    return kExitOk;
  }
  if (arguments->positionals.size() != 1) {
    return Fail(kExitBadArguments, "run needs exactly one GRAPH file (see plexus run --help)");
  }
  auto run_options = ParseRunOptions(*arguments);
  if (!run_options.ok()) return Fail(run_options.status());

  PluginCatalog catalog;
  if (Status loaded = LoadPlugins(*arguments, catalog); !loaded.ok()) {
    return Fail(kExitFailed, loaded.message());
  }
  CheckedGraph checked;
  if (!LoadAndCheck(arguments->positionals[0], *arguments, catalog, checked)) return kExitFailed;
  const graph::GraphSpec& graph = checked.loaded.graph;
  auto domain = ResolveDomainId(*arguments, graph.domain_id);
  if (!domain.ok()) return Fail(domain.status());
  run_options->domain_id = *domain;
  auto seed = ResolveSeed(*arguments, graph);
  if (!seed.ok()) return Fail(seed.status());
  run_options->seed = *seed;
  if (run_options->dds) {
    auto security = ReadSecurity(*arguments, graph.enclave, graph.enclave_where);
    if (!security.ok()) return Fail(security.status());
    run_options->security = *std::move(security);
  }

  // A run directory nothing was written to is removed at the end: runs without recorders leave
  // nothing behind.
  struct RemoveIfEmpty {
    std::filesystem::path directory;
    ~RemoveIfEmpty() {
      std::error_code not_empty;
      if (!directory.empty()) std::filesystem::remove(directory, not_empty);
    }
  } created_directory;
  if (auto chosen = arguments->Value("output-dir")) {
    run_options->output_directory = *chosen;
  } else {
    auto directory = CreateRunDirectory(arguments->positionals[0], std::time(nullptr));
    if (!directory.ok()) return Fail(directory.status());
    created_directory.directory = *directory;
    run_options->output_directory = directory->string();
    std::fprintf(stderr, "plexus: output directory %s\n", run_options->output_directory.c_str());
  }
  return RunGraph(checked, catalog, *arguments, *std::move(run_options));
}

int CheckCommand(const std::vector<std::string>& argv) {
  const std::vector<OptionSpec> options = {kSetOption, kHostOption, kPluginOption};
  auto arguments = ParseArguments(argv, options);
  if (!arguments.ok()) return Fail(arguments.status());
  if (arguments->help) {
    std::cout << FormatHelp("plexus check GRAPH|SYSTEM [options]",
                            "Loads and validates a graph without running anything; prints every "
                            "problem with file:line,\nor the resolved graph when there is none "
                            "(with --host, that host's part). A system file (root <system>) is\n"
                            "checked with every graph it names and the topics between its "
                            "processes (docs/deployment.md).",
                            options);
    return kExitOk;
  }
  if (arguments->positionals.size() != 1) {
    return Fail(kExitBadArguments, "check needs exactly one GRAPH file (see plexus check --help)");
  }
  if (IsSystemFile(arguments->positionals[0])) {
    if (arguments->Has("set")) {
      return Fail(kExitBadArguments,
                  "--set changes a graph; a system file's processes take --set in their <arg>s");
    }
    return CheckSystemCommand(arguments->positionals[0], arguments->All("plugin"));
  }
  PluginCatalog catalog;
  if (Status loaded = LoadPlugins(*arguments, catalog); !loaded.ok()) {
    return Fail(kExitFailed, loaded.message());
  }
  CheckedGraph checked;
  if (!LoadAndCheck(arguments->positionals[0], *arguments, catalog, checked)) return kExitFailed;
  std::cout << graph::DescribeResolvedGraph(checked.loaded.graph, *checked.validation.graph);
  return kExitOk;
}

int PluginsCommand(const std::vector<std::string>& argv) {
  const std::vector<OptionSpec> options = {
      {"format", "text|markdown|json",
       "with TYPE: text for people (default), markdown for READMEs, json for tools"},
      kPluginOption};
  auto arguments = ParseArguments(argv, options);
  if (!arguments.ok()) return Fail(arguments.status());
  if (arguments->help) {
    std::cout << FormatHelp("plexus plugins [TYPE] [options]",
                            "Without TYPE: every component type on the plugin search path, one "
                            "line each, and every refused file.\nWith TYPE: its ports, parameters, "
                            "trigger and plugin file (--format).\nSearch path: the directories in "
                            "$PLEXUS_PLUGIN_PATH, then plexus/plugins next to the libplexus this "
                            "host loaded\n(<prefix>/lib/plexus/plugins when installed, "
                            "build/lib/plexus/plugins in a build tree).",
                            options);
    return kExitOk;
  }
  if (arguments->positionals.size() > 1) {
    return Fail(kExitBadArguments, "plugins takes at most one TYPE (see plexus plugins --help)");
  }
  const std::string format = arguments->Value("format").value_or("text");
  if (format != "text" && format != "markdown" && format != "json") {
    return Fail(kExitBadArguments,
                "--format must be text, markdown or json, not \"" + format + "\"");
  }
  if (format != "text" && arguments->positionals.empty()) {
    return Fail(kExitBadArguments,
                "--format " + format + " describes one TYPE; the list of types is text only");
  }
  PluginCatalog catalog;
  if (Status loaded = LoadPlugins(*arguments, catalog); !loaded.ok()) {
    return Fail(kExitFailed, loaded.message());
  }
  if (arguments->positionals.empty()) {
    std::size_t width = 0;
    for (const std::string& name : catalog.TypeNames()) width = std::max(width, name.size());
    for (const std::string& name : catalog.TypeNames()) {
      std::cout << name << std::string(width - name.size() + 2, ' ')
                << catalog.Find(name)->description << "\n";
    }
    std::cout << "\nTotal: " << catalog.TypeNames().size() << " component types in "
              << catalog.plugins().size() << " plugins\n";
    for (const std::string& refusal : catalog.problems()) {
      std::cerr << "refused: " << refusal << "\n";
    }
    return kExitOk;
  }
  const std::string& type = arguments->positionals[0];
  const graph::ComponentSchema* schema = catalog.Find(type);
  if (schema == nullptr) {
    std::string known;
    for (const std::string& name : catalog.TypeNames()) known += (known.empty() ? "" : ", ") + name;
    return Fail(kExitFailed, "no component type \"" + type + "\"; known types: " +
                                 (known.empty() ? "none (is PLEXUS_PLUGIN_PATH set?)" : known));
  }
  const internal::LoadedPlugin& plugin = *catalog.PluginOf(type);
  if (format == "markdown")
    std::cout << ComponentMarkdown(*schema);
  else if (format == "json")
    std::cout << ComponentJson(*schema, plugin);
  else
    std::cout << ComponentText(*schema, plugin);
  return kExitOk;
}

}  // namespace plexus::cli
