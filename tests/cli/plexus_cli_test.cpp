// The plexus executable as users run it: real processes, real files, real signals, real Fast
// DDS between two processes on loopback. Each DDS test has a domain id of its own.
#include <fastrtps/config.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "plexus/plugin.h"
#include "support/files.h"
#include "support/process.h"

namespace plexus {
namespace {

using ::testing::AllOf;
using testing::ChildProcess;
using ::testing::HasSubstr;
using testing::ProcessResult;
using testing::RunProcess;

const std::string kPlexus = std::string(PLEXUS_BINARY_DIR) + "/bin/plexus";
const std::string kExample = std::string(PLEXUS_SOURCE_DIR) + "/configs/examples/closed_loop.xml";
const std::string kGraphs = std::string(PLEXUS_TEST_DATA_DIR) + "/graphs/";
const std::string kProbePlugin = std::string(PLEXUS_TEST_PLUGIN_FILE);

using testing::CellsOf;
using testing::LinesOf;
using testing::ReadFile;
using testing::TemporaryDirectory;

// The "lifecycle: <call>" lines of the probes, as "<component> <call>".
std::vector<std::string> LifecycleCalls(const std::string& stderr_text) {
  std::vector<std::string> calls;
  for (const std::string& line : LinesOf(stderr_text)) {
    const auto marker = line.find("] lifecycle: ");
    if (marker == std::string::npos) continue;
    const auto open = line.rfind('[', marker);
    calls.push_back(line.substr(open + 1, marker - open - 1) + " " +
                    line.substr(marker + std::string("] lifecycle: ").size()));
  }
  return calls;
}

TEST(PlexusCli, HelpAndUsageErrors) {
  ProcessResult help = RunProcess({kPlexus, "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out,
              AllOf(HasSubstr("run GRAPH"), HasSubstr("check GRAPH"), HasSubstr("plugins [TYPE]")));
  for (const char* verb : {"run", "check", "launch", "plugins"}) {
    ProcessResult verb_help = RunProcess({kPlexus, verb, "--help"});
    EXPECT_EQ(verb_help.exit_code, 0) << verb;
    EXPECT_THAT(verb_help.out, HasSubstr(std::string("Usage: plexus ") + verb)) << verb;
  }
  ProcessResult unknown_verb = RunProcess({kPlexus, "deploy"});
  EXPECT_EQ(unknown_verb.exit_code, 3);
  EXPECT_EQ(unknown_verb.err,
            "plexus: unknown verb \"deploy\"; verbs: run, check, launch, security, plugins, test, "
            "new, interface, can, version, topic, node, graph, record, play, param (see plexus "
            "--help)\n");
  ProcessResult typo = RunProcess({kPlexus, "plugns"});
  EXPECT_EQ(typo.exit_code, 3);
  EXPECT_THAT(typo.err, HasSubstr("plexus: unknown verb \"plugns\"; did you mean \"plugins\"? "
                                  "verbs: run, "));
  ProcessResult no_graph = RunProcess({kPlexus, "run"});
  EXPECT_EQ(no_graph.exit_code, 3);
  EXPECT_EQ(no_graph.err, "plexus: run needs exactly one GRAPH file (see plexus run --help)\n");
  ProcessResult bad_duration = RunProcess({kPlexus, "run", kExample, "--duration", "soon"});
  EXPECT_EQ(bad_duration.exit_code, 3);
  EXPECT_EQ(bad_duration.err,
            "plexus: --duration needs a positive number of seconds, not \"soon\"\n");
  ProcessResult bad_option = RunProcess({kPlexus, "run", kExample, "--fast"});
  EXPECT_EQ(bad_option.exit_code, 3);
  EXPECT_THAT(bad_option.err, HasSubstr("plexus: unknown option --fast; valid options: --sim"));
}

TEST(PlexusCli, DomainComesFromTheCommandLineThenTheGraphThenTheEnvironment) {
  ProcessResult bad_environment =
      RunProcess({kPlexus, "run", kExample, "--sim", "--duration", "0.1", "--no-dds"},
                 {"PLEXUS_DOMAIN=seven"});
  EXPECT_EQ(bad_environment.exit_code, 3);
  EXPECT_EQ(bad_environment.err, "plexus: PLEXUS_DOMAIN must be an integer, not \"seven\"\n");
  // The command line wins over the environment (which is then never read).
  TemporaryDirectory output;
  ProcessResult command_line =
      RunProcess({kPlexus, "run", kExample, "--sim", "--duration", "0.1", "--no-dds", "--domain",
                  "66", "--output-dir", output.str()},
                 {"PLEXUS_DOMAIN=seven"});
  EXPECT_EQ(command_line.exit_code, 0) << command_line.err;
  // A graph with a domain attribute wins over the environment too.
  ProcessResult graph_domain =
      RunProcess({kPlexus, "run", kGraphs + "dds_writer.xml", "--sim", "--duration", "0.1"},
                 {"PLEXUS_DOMAIN=seven"});
  EXPECT_EQ(graph_domain.exit_code, 0) << graph_domain.err;
  ProcessResult out_of_range =
      RunProcess({kPlexus, "run", kExample, "--sim", "--duration", "0.1", "--domain", "233"});
  EXPECT_EQ(out_of_range.exit_code, 3);
  EXPECT_EQ(out_of_range.err, "plexus: DDS domain id 233 is out of range [0, 232]\n");
}

TEST(PlexusCli, PluginsListsEveryTypeAndDescribesOne) {
  ProcessResult list = RunProcess({kPlexus, "plugins"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  for (const char* type : {"std/SignalSource", "std/Gain", "std/FirstOrderPlant", "std/Pid",
                           "std/Delay", "std/CsvRecorder"}) {
    EXPECT_THAT(list.out, HasSubstr(type));
    ProcessResult described = RunProcess({kPlexus, "plugins", type});
    EXPECT_EQ(described.exit_code, 0) << type << ": " << described.err;
  }
  ProcessResult pid = RunProcess({kPlexus, "plugins", "std/Pid"});
  ASSERT_EQ(pid.exit_code, 0) << pid.err;
  EXPECT_THAT(pid.out,
              AllOf(HasSubstr("Component Details:"), HasSubstr("Plugin Details:"),
                    HasSubstr("libplexus_std.so"), HasSubstr("Inputs:"), HasSubstr("measurement"),
                    HasSubstr("plexus::msg::Scalar"), HasSubstr("Parameters:"), HasSubstr("kp"),
                    HasSubstr("periodic, default rate")));
  ProcessResult recorder = RunProcess({kPlexus, "plugins", "std/CsvRecorder"});
  ASSERT_EQ(recorder.exit_code, 0) << recorder.err;
  EXPECT_THAT(recorder.out, AllOf(HasSubstr("type                any (the type of each topic"),
                                  HasSubstr("range               [16, 16777216]")));
  ProcessResult unknown = RunProcess({kPlexus, "plugins", "std/Pd"});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_THAT(unknown.err, AllOf(HasSubstr("no component type \"std/Pd\""), HasSubstr("std/Pid")));
}

TEST(PlexusCli, PluginsDescribesATypeAsMarkdownForReadmesAndAsJsonForTools) {
  ProcessResult markdown = RunProcess({kPlexus, "plugins", "std/Gain", "--format", "markdown"});
  ASSERT_EQ(markdown.exit_code, 0) << markdown.err;
  EXPECT_THAT(markdown.out,
              AllOf(HasSubstr("**Trigger:** on input \"u\""),
                    HasSubstr("| `u` | `plexus::msg::Scalar` | yes | yes | — | "),
                    HasSubstr("| `output_max` | real | `inf` | any, infinity allowed | ")));
  EXPECT_THAT(markdown.out, ::testing::Not(HasSubstr("libplexus_std.so")));  // same everywhere

  TemporaryDirectory directory;
  const std::string json_file = directory / "gain.json";
  ProcessResult json = RunProcess({kPlexus, "plugins", "std/Gain", "--format=json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  std::ofstream(json_file) << json.out;
  ProcessResult parsed = RunProcess(
      {"/usr/bin/python3", "-c",
       "import json, sys\n"
       "v = json.load(open(sys.argv[1]))\n"
       "assert v['type'] == 'std/Gain', v['type']\n"
       "assert v['plugin']['file'].endswith('/libplexus_std.so'), v['plugin']\n"
       "assert v['trigger'] == {'kind': 'input', 'input': 'u'}, v['trigger']\n"
       "assert [p['name'] for p in v['inputs']] == ['u'] and v['inputs'][0]['required']\n"
       "assert [p['name'] for p in v['outputs']] == ['y']\n"
       "p = {q['name']: q for q in v['parameters']}\n"
       "assert p['gain']['default'] == 1 and p['output_max']['default'] == 'inf', p\n"
       "print(' '.join(p))",
       json_file});
  EXPECT_EQ(parsed.exit_code, 0) << parsed.err;
  EXPECT_EQ(parsed.out, "gain bias output_min output_max\n");

  ProcessResult bad_format = RunProcess({kPlexus, "plugins", "std/Gain", "--format", "html"});
  EXPECT_EQ(bad_format.exit_code, 3);
  EXPECT_EQ(bad_format.err, "plexus: --format must be text, markdown or json, not \"html\"\n");
  ProcessResult list_as_json = RunProcess({kPlexus, "plugins", "--format", "json"});
  EXPECT_EQ(list_as_json.exit_code, 3);
  EXPECT_EQ(list_as_json.err,
            "plexus: --format json describes one TYPE; the list of types is text only\n");
}

TEST(PlexusCli, VersionNamesTheReleaseSdkAbiFastDdsAndCompiler) {
  const std::string expected = std::string("Plexus ") + PLEXUS_VERSION + "\n  SDK ABI   " +
                               std::to_string(PLEXUS_ABI_MAJOR) + "." +
                               std::to_string(PLEXUS_ABI_MINOR) + "\n  Fast DDS  " +
                               FASTRTPS_VERSION_STR + "\n  compiler  " + PLEXUS_COMPILER_ID + "\n";
  for (const char* spelling : {"--version", "version"}) {
    ProcessResult version = RunProcess({kPlexus, spelling});
    EXPECT_EQ(version.exit_code, 0) << spelling;
    EXPECT_EQ(version.out, expected) << spelling;
  }
  ProcessResult extra = RunProcess({kPlexus, "version", "now"});
  EXPECT_EQ(extra.exit_code, 3);
  EXPECT_EQ(extra.err, "plexus: version takes no arguments, not \"now\"\n");
}

TEST(PlexusCli, PluginNotFoundIsOneSentence) {
  ProcessResult result = RunProcess({kPlexus, "plugins", "--plugin", "acme_sensors"},
                                    {"PLEXUS_PLUGIN_PATH=/nonexistent/plugins"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, AllOf(HasSubstr("plugin \"acme_sensors\" not found: looked for "
                                          "libacme_sensors.so in /nonexistent/plugins, "),
                                HasSubstr("(add its directory to PLEXUS_PLUGIN_PATH)")));
}

TEST(PlexusCli, CheckPrintsTheResolvedGraph) {
  ProcessResult result = RunProcess({kPlexus, "check", kExample});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, AllOf(HasSubstr("closed_loop"), HasSubstr("controller"),
                                HasSubstr("std/Pid"), HasSubstr("plant_output")));
}

TEST(PlexusCli, CheckReportsEveryProblemWithFileAndLine) {
  const std::string graph = kGraphs + "invalid.xml";
  ProcessResult result = RunProcess({kPlexus, "check", graph});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err,
              AllOf(HasSubstr(graph + ":2: error: component \"controller\" (std/Pd): unknown "
                                      "component type \"std/Pd\"; did you mean \"std/Pid\"?"),
                    HasSubstr(graph + ":6: error:"), HasSubstr("time_constant"),
                    HasSubstr("nothing was run")));
  ProcessResult run = RunProcess({kPlexus, "run", graph, "--sim", "--duration", "1"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("nothing was run"));
}

TEST(PlexusCli, SetOverridesAParameterFromTheCommandLine) {
  ProcessResult bad = RunProcess({kPlexus, "check", kExample, "--set", "controller.kp=fast"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.err, AllOf(HasSubstr("command line"), HasSubstr("kp"), HasSubstr("\"fast\"")));
  ProcessResult good = RunProcess({kPlexus, "check", kExample, "--set", "controller.kp=3.5"});
  EXPECT_EQ(good.exit_code, 0) << good.err;
  EXPECT_THAT(good.out, HasSubstr("3.5"));
}

TEST(PlexusCli, CheckRunsEveryCheckAComponentMakesOnItsParameters) {
  // What configure refuses, check refuses first, with the place (here the command line).
  const ProcessResult limits =
      RunProcess({kPlexus, "check", kExample, "--set", "controller.output_min=5", "--set",
                  "controller.output_max=-5"});
  EXPECT_EQ(limits.exit_code, 1);
  EXPECT_THAT(limits.err, HasSubstr("command line: error: component \"controller\" (std/Pid): "
                                    "output_min (5) must be less than output_max (-5)"));
  const ProcessResult schedule =
      RunProcess({kPlexus, "check", kExample, "--set", "controller.schedule=fuzzy"});
  EXPECT_EQ(schedule.exit_code, 1);
  EXPECT_THAT(schedule.err, HasSubstr("closed_loop.xml:17: error: component \"controller\" "
                                      "(std/Pid): schedule_bounds: a gain schedule needs at least "
                                      "two bounds (one subrange), not 0"));
  const ProcessResult run = RunProcess({kPlexus, "run", kExample, "--sim", "--duration", "1",
                                        "--no-dds", "--set", "controller.schedule=fuzzy"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("nothing was run"));
}

TEST(PlexusCli, TwoLockstepRunsWriteIdenticalFiles) {
  TemporaryDirectory first;
  TemporaryDirectory second;
  for (const TemporaryDirectory* directory : {&first, &second}) {
    ProcessResult run = RunProcess({kPlexus, "run", kExample, "--sim", "--duration", "20",
                                    "--domain", "61", "--output-dir", directory->str()});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.out, HasSubstr("ran graph \"closed_loop\" for 20.000 s of simulated time"));
  }
  for (const char* file : {"setpoint.csv", "command.csv", "plant_output.csv"}) {
    const std::string a = ReadFile(first / file);
    const std::string b = ReadFile(second / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, b) << file << " differs between two runs of the same graph";
  }
  // 20 s of a 1 kHz plant: 20000 rows and the header, nothing lost at shutdown.
  EXPECT_EQ(LinesOf(ReadFile(first / "plant_output.csv")).size(), 20001u);
}

// The directory a run printed on stderr as its output directory, or "".
std::string PrintedOutputDirectory(const std::string& stderr_text) {
  const std::string marker = "plexus: output directory ";
  for (const std::string& line : LinesOf(stderr_text)) {
    if (line.rfind(marker, 0) == 0) return line.substr(marker.size());
  }
  return "";
}

// `plexus run ARGS...` from `directory` as its working directory, with `environment` added.
ProcessResult RunIn(const TemporaryDirectory& directory, std::vector<std::string> arguments,
                    const std::vector<std::string>& environment = {}) {
  std::vector<std::string> argv = {"/bin/sh",       "-c",    "cd \"$0\" && exec \"$@\"",
                                   directory.str(), kPlexus, "run"};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return RunProcess(argv, environment);
}

TEST(PlexusCli, ARunWithoutOutputDirWritesToANewDirectoryUnderTheStateHome) {
  TemporaryDirectory state;
  TemporaryDirectory work;
  const std::vector<std::string> environment = {"XDG_STATE_HOME=" + state.str()};
  ProcessResult run = RunIn(work, {kExample, "--sim", "--duration", "1", "--no-dds"}, environment);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::filesystem::path directory = PrintedOutputDirectory(run.err);
  EXPECT_EQ(directory.parent_path(), std::filesystem::path(state.str()) / "plexus" / "runs");
  EXPECT_THAT(directory.filename().string(),
              ::testing::MatchesRegex("closed_loop-[0-9]{8}-[0-9]{6}"));
  // The recorder's files went there, and nothing into the working directory.
  for (const char* file : {"setpoint.csv", "command.csv", "plant_output.csv"}) {
    EXPECT_GT(LinesOf(ReadFile(directory / file)).size(), 100u) << file;
  }
  EXPECT_TRUE(std::filesystem::is_empty(work.str()));

  // A second run in the same second gets a directory of its own: every name it could take for
  // the next seconds is taken already.
  const std::time_t now = std::time(nullptr);
  for (std::time_t second = now; second < now + 30; ++second) {
    std::tm local{};
    localtime_r(&second, &local);
    char name[64];
    std::strftime(name, sizeof name, "closed_loop-%Y%m%d-%H%M%S", &local);
    std::filesystem::create_directories(directory.parent_path() / name);
  }
  ProcessResult again =
      RunIn(work, {kExample, "--sim", "--duration", "0.1", "--no-dds"}, environment);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_THAT(PrintedOutputDirectory(again.err), ::testing::EndsWith("-2"));
  EXPECT_TRUE(std::filesystem::exists(PrintedOutputDirectory(again.err) + "/setpoint.csv"));

  // A run that writes nothing leaves nothing.
  std::ofstream(work / "quiet.xml") << R"(<graph>
  <component name="source" type="std/SignalSource"><output port="y" topic="y"/></component>
</graph>
)";
  ProcessResult quiet =
      RunIn(work, {"quiet.xml", "--sim", "--duration", "0.1", "--no-dds"}, environment);
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_THAT(PrintedOutputDirectory(quiet.err), HasSubstr("/plexus/runs/quiet-"));
  EXPECT_FALSE(std::filesystem::exists(PrintedOutputDirectory(quiet.err)));

  // --output-dir, relative to the working directory; nothing printed.
  ProcessResult chosen =
      RunIn(work, {kExample, "--sim", "--duration", "0.1", "--no-dds", "--output-dir", "out"},
            environment);
  ASSERT_EQ(chosen.exit_code, 0) << chosen.err;
  EXPECT_EQ(PrintedOutputDirectory(chosen.err), "");
  EXPECT_TRUE(std::filesystem::exists(work / "out/setpoint.csv"));

  // A relative XDG_STATE_HOME is not one (the XDG base directory spec): $HOME/.local/state.
  TemporaryDirectory home;
  ProcessResult relative = RunIn(home, {kExample, "--sim", "--duration", "0.1", "--no-dds"},
                                 {"XDG_STATE_HOME=state", "HOME=" + home.str()});
  ASSERT_EQ(relative.exit_code, 0) << relative.err;
  EXPECT_THAT(PrintedOutputDirectory(relative.err),
              HasSubstr(home / ".local/state/plexus/runs/closed_loop-"));
  ProcessResult homeless =
      RunProcess({"/usr/bin/env", "-u", "HOME", "-u", "XDG_STATE_HOME", kPlexus, "run", kExample,
                  "--sim", "--duration", "0.1", "--no-dds"});
  EXPECT_EQ(homeless.exit_code, 1);
  EXPECT_EQ(homeless.err,
            "plexus: neither XDG_STATE_HOME nor HOME is set, so a run has no default output "
            "directory; give --output-dir DIR\n");
}

TEST(PlexusCli, LifecycleRunsInGraphOrderAndShutsDownInReverseOnSignals) {
  for (int stop_signal : {SIGINT, SIGTERM}) {
    ChildProcess run(
        {kPlexus, "run", kGraphs + "lifecycle.xml", "--no-dds", "--plugin", kProbePlugin});
    // Wait until the run is under way (a condition, not a sleep), then stop it like a user.
    ASSERT_TRUE(run.WaitForStderr("[c] lifecycle: activate", std::chrono::seconds(20)));
    run.Signal(stop_signal);
    ProcessResult result = run.Wait(std::chrono::seconds(20));
    EXPECT_EQ(result.exit_code, 0) << strsignal(stop_signal) << "\n" << result.err;
    EXPECT_THAT(LifecycleCalls(result.err),
                ::testing::ElementsAre("a configure", "b configure", "c configure", "a activate",
                                       "b activate", "c activate", "c deactivate", "b deactivate",
                                       "a deactivate", "c cleanup", "b cleanup", "a cleanup"))
        << strsignal(stop_signal);
    EXPECT_THAT(result.out, HasSubstr("ran graph \"lifecycle\""));
  }
}

TEST(PlexusCli, AFailedConfigureUndoesWhatWasDoneAndNamesTheComponent) {
  ProcessResult result =
      RunProcess({kPlexus, "run", kGraphs + "lifecycle.xml", "--sim", "--duration", "1", "--no-dds",
                  "--plugin", kProbePlugin, "--set", "b.fail=configure"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr("plexus: component \"b\" (test/LifecycleProbe): configure "
                                    "failed: asked to fail configure"));
  EXPECT_THAT(LifecycleCalls(result.err),
              ::testing::ElementsAre("a configure", "b configure", "b cleanup", "a cleanup"));
}

TEST(PlexusCli, AStepErrorFaultsTheComponentAndFailsTheRun) {
  ProcessResult result =
      RunProcess({kPlexus, "run", kGraphs + "lifecycle.xml", "--sim", "--duration", "1", "--no-dds",
                  "--plugin", kProbePlugin, "--set", "b.fail=step"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.out, HasSubstr("fault"));
  EXPECT_THAT(result.err, HasSubstr("a component faulted"));
}

TEST(PlexusCli, RealTimeSchedulingRefusedByTheOsIsAPlainWarning) {
  // An unprivileged user namespace cannot have SCHED_FIFO (whoever runs the test).
  ProcessResult refused = RunProcess({"/usr/bin/unshare", "--user", kPlexus, "run",
                                      kGraphs + "realtime.xml", "--duration", "0.2", "--no-dds"});
  if (refused.exit_code == 1 && refused.err.find("unshare") != std::string::npos) {
    GTEST_SKIP() << "user namespaces are not available here: " << refused.err;
  }
  EXPECT_EQ(refused.exit_code, 0) << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("[WARN] [executor] SCHED_FIFO priority 50 not applied "
                                     "(Operation not permitted); running with normal scheduling"));
  EXPECT_THAT(refused.out, HasSubstr("ran graph \"realtime\""));
}

// What `plexus check` passed before and could not run: a rate whose period rounds to 0 ns, a graph
// with nothing in it, CPUs this machine lacks, and files that never end.
TEST(PlexusCli, CheckRefusesGraphsThatCannotRun) {
  TemporaryDirectory directory;
  const auto check = [&](const std::string& name, const std::string& text) {
    std::ofstream(directory / name) << text;
    return RunProcess({kPlexus, "check", directory / name});
  };
  ProcessResult result = check("fast.xml", R"(<graph>
  <component name="source" type="std/SignalSource" rate="3e9"><output port="y" topic="y"/>
  </component>
</graph>
)");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err, directory / "fast.xml" +
                            ":2: error: attribute rate of <component>: rate 3e+09 Hz is out of "
                            "range [1e-06, 1e+06] Hz (a period from 1 us to 11.6 days)\nplexus: " +
                            directory / "fast.xml" + ": 1 error, nothing was run\n");

  result = check("empty.xml", "<?xml version=\"1.0\"?>\n<graph name=\"nothing\"/>\n");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err, directory / "empty.xml" +
                            ":2: error: the graph has no components, so a run would do nothing; "
                            "add a <component>, or an <include> of a file that has some\nplexus: " +
                            directory / "empty.xml" + ": 1 error, nothing was run\n");

  // Linux has at most 8192 CPUs (NR_CPUS), numbered from 0.
  result = check("pinned.xml", R"(<graph>
  <executor cpus="8192"/>
  <component name="source" type="std/SignalSource"><output port="y" topic="y"/></component>
</graph>
)");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr(directory / "pinned.xml" +
                                    ":2: error: <executor>: CPU 8192 is not available to this "
                                    "process; it may run on CPUs "));

  result = RunProcess({kPlexus, "check", "/dev/zero"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err,
            "/dev/zero: error: cannot read graph file: it is a character device, not a file\n"
            "plexus: /dev/zero: 1 error, nothing was run\n");
  // A pipe that never ends is read up to the limit, not until memory runs out.
  result = RunProcess({"/bin/sh", "-c", "yes | exec \"$0\" check /dev/stdin", kPlexus});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err,
            "/dev/stdin: error: cannot read graph file: it is larger than the 16 MiB limit for "
            "graph files\nplexus: /dev/stdin: 1 error, nothing was run\n");
  std::ofstream(directory / "top.xml") << R"(<graph>
  <component name="source" type="std/SignalSource"><output port="y" topic="y"/></component>
  <include file="/dev/zero"/>
</graph>
)";
  result = RunProcess({kPlexus, "check", directory / "top.xml"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr(directory / "top.xml" +
                                    ":3: error: cannot read included file \"/dev/zero\" "
                                    "(/dev/zero): it is a character device, not a file\n"));
}

TEST(PlexusCli, PluginsSaysWhichRealParametersAllowInfinity) {
  const ProcessResult pid = RunProcess({kPlexus, "plugins", "std/Pid"});
  ASSERT_EQ(pid.exit_code, 0) << pid.err;
  EXPECT_THAT(pid.out, AllOf(HasSubstr("  output_min\n    type                real\n    default  "
                                       "           -inf\n    range               any, infinity "
                                       "allowed\n"),
                             HasSubstr("  kp\n    type                real\n    default        "
                                       "     1\n    range               >= 0\n")));
}

TEST(PlexusCli, PluginsSaysWhichParametersMayChangeAtRunTime) {
  const ProcessResult gain = RunProcess({kPlexus, "plugins", "std/Gain"});
  ASSERT_EQ(gain.exit_code, 0) << gain.err;
  EXPECT_THAT(gain.out, HasSubstr("  gain\n    type                real\n    default             "
                                  "1\n    range               any\n    runtime changeable  yes "
                                  "(plexus param set)\n"));
  const ProcessResult pid = RunProcess({kPlexus, "plugins", "std/Pid"});
  ASSERT_EQ(pid.exit_code, 0) << pid.err;
  EXPECT_THAT(pid.out, HasSubstr("    range               >= 0\n    runtime changeable  no\n"));
}

// The complete rows of a CSV file that is still being written (a row may be cut short at the end).
std::vector<std::string> CompleteRows(const std::string& path) {
  std::string text = ReadFile(path);
  text.erase(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  return LinesOf(text);
}

// The steps column of `component` in a `plexus run` report.
std::uint64_t StepsInReport(const std::string& report, const std::string& component) {
  for (const std::string& line : LinesOf(report)) {
    std::istringstream cells(line);
    std::string name, type;
    std::uint64_t steps = 0;
    if (cells >> name >> type >> steps && name == component) return steps;
  }
  return 0;
}

TEST(PlexusCli, TwoProcessesExchangeATopicOverFastDds) {
  TemporaryDirectory output;
  const std::string domain = "62";
  // The reader runs until it has everything; the writer starts once the reader is seen on the
  // domain (with the tool users would take), so that it does not write for nobody.
  ChildProcess reader({kPlexus, "run", kGraphs + "dds_reader.xml", "--domain", domain,
                       "--output-dir", output.str()});
  ProcessResult seen = RunProcess({kPlexus, "topic", "info", "signal", "--domain", domain,
                                   "--timeout", "30", "--expect", "readers>=1"});
  ASSERT_EQ(seen.exit_code, 0) << seen.out << seen.err;
  ProcessResult writer = RunProcess(
      {kPlexus, "run", kGraphs + "dds_writer.xml", "--domain", domain, "--duration", "4"});
  ASSERT_EQ(writer.exit_code, 0) << writer.err;
  // One sample per step; on a busy machine the wall clock's overruns make them fewer than 800.
  const std::uint64_t written = StepsInReport(writer.out, "source");
  ASSERT_GT(written, 0u) << writer.out;
  // The recorder flushes its rows while it runs: wait until the last sample has gone through
  // the gain and both rows are in the files, then stop the reader as a user would.
  const auto recorded = [&] {
    const std::vector<std::string> signal = CompleteRows(output / "signal.csv");
    return signal.size() > 1 && CellsOf(signal.back()).size() == 4 &&
           CellsOf(signal.back())[2] == std::to_string(written) &&
           CompleteRows(output / "scaled.csv").size() == signal.size();
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!recorded() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  reader.Signal(SIGINT);
  ProcessResult read = reader.Wait(std::chrono::seconds(30));
  ASSERT_EQ(read.exit_code, 0) << read.err;

  const auto signal_rows = LinesOf(ReadFile(output / "signal.csv"));
  const auto scaled_rows = LinesOf(ReadFile(output / "scaled.csv"));
  // Every sample from the first one after the writer matched the reader to the last one written
  // arrived (samples written before the match are gone: the topic is volatile).
  ASSERT_GT(signal_rows.size(), 1u) << read.err;
  ASSERT_EQ(CellsOf(signal_rows.back()).size(), 4u) << signal_rows.back();
  EXPECT_EQ(std::stoull(CellsOf(signal_rows.back())[2]), written) << read.err;
  ASSERT_EQ(scaled_rows.size(), signal_rows.size());
  // Samples keep the writer's header: seq counts up by one (reliable, nothing lost once
  // matched), and every arrival triggered the gain once, in the same tick.
  std::uint64_t previous_seq = 0;
  for (std::size_t row = 1; row < signal_rows.size(); ++row) {
    const std::vector<std::string> cells = CellsOf(signal_rows[row]);
    ASSERT_EQ(cells.size(), 4u) << signal_rows[row];
    const std::uint64_t seq = std::stoull(cells[2]);
    if (previous_seq != 0) {
      EXPECT_EQ(seq, previous_seq + 1) << "row " << row;
    }
    previous_seq = seq;
    const std::vector<std::string> scaled = CellsOf(scaled_rows[row]);
    ASSERT_EQ(scaled.size(), 4u);
    EXPECT_EQ(scaled[0], cells[0]) << "the gain ran in the tick the sample arrived";
    EXPECT_DOUBLE_EQ(std::stod(scaled[3]), 10.0 * std::stod(cells[3]));
  }
}

}  // namespace
}  // namespace plexus
