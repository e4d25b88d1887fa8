#include "cli/verbs.h"

#include <fastrtps/config.h>

#include <algorithm>
#include <iostream>

#include "cli/arguments.h"
#include "cli/can_command.h"
#include "cli/commands.h"
#include "cli/graph_loading.h"
#include "plexus/plugin.h"

namespace plexus::cli {

const std::vector<Verb>& Verbs() {
  static const std::vector<Verb> verbs = {
      {.name = "run",
       .synopsis = "GRAPH",
       .summary = "load, check and run a graph (wall clock, or --sim for lockstep time)",
       .run = RunCommand},
      {.name = "check",
       .synopsis = "GRAPH|SYSTEM",
       .summary = "validate a graph (or a system file) and print it resolved; runs nothing",
       .run = CheckCommand},
      {.name = "launch",
       .synopsis = "SYSTEM",
       .summary = "check a system file, run its processes here, restart and stop them in order",
       .run = LaunchCommand},
      {.name = "security",
       .subverbs = kSecurityVerbs,
       .synopsis = "create-keystore|create-enclaves",
       .summary = "DDS Security: a keystore, and a system's enclaves with derived permissions",
       .run = SecurityCommand},
      {.name = "plugins",
       .synopsis = "[TYPE]",
       .summary = "list component types, or describe one (--format markdown|json)",
       .run = PluginsCommand},
      {.name = "test",
       .synopsis = "FILE...",
       .summary = "run config-driven integration tests (*.test.xml)",
       .run = TestCommand},
      {.name = "new",
       .subverbs = {"plugin"},
       .synopsis = "plugin NAME",
       .summary = "write a new plugin folder that builds and passes its test",
       .run = NewCommand},
      {.name = "interface",
       .subverbs = kInterfaceVerbs,
       .synopsis = "list|show TYPE",
       .summary = "message types and their fields",
       .run = InterfaceCommand},
      {.name = "can",
       .subverbs = kCanVerbs,
       .synopsis = "dump|send|decode",
       .summary = "CAN buses: dump frames (candump), send one (cansend), decode CANopen logs",
       .run = CanCommand},
      {.name = "version",
       .summary = "the Plexus release, SDK ABI, Fast DDS and compiler (also --version)",
       .run = VersionCommand},
      {.name = "topic",
       .subverbs = {"list", "info", "echo", "hz", "bw", "delay", "pub"},
       .synopsis = "list|info|echo|hz|bw|delay|pub",
       .summary = "topics, QoS matching, samples, rate, bandwidth",
       .dds_tool = true,
       .run = TopicCommand},
      {.name = "node",
       .subverbs = {"list"},
       .synopsis = "list",
       .summary = "participants with their process and host",
       .dds_tool = true,
       .run = NodeCommand},
      {.name = "graph",
       .summary = "the live graph of participants and topics (DOT or SVG)",
       .dds_tool = true,
       .run = GraphCommand},
      {.name = "record",
       .summary = "topics to an MCAP file (Foxglove, PlotJuggler); record info FILE",
       .dds_tool = true,
       .run = RecordCommand},
      {.name = "play",
       .synopsis = "FILE",
       .summary = "an MCAP recording back onto the domain",
       .dds_tool = true,
       .run = PlayCommand},
      {.name = "param",
       .subverbs = {"list", "get", "set"},
       .synopsis = "list|get|set",
       .summary = "the parameters of running hosts, changed while they run",
       .dds_tool = true,
       .run = ParamCommand},
  };
  return verbs;
}

const Verb* FindVerb(const std::string& name) {
  const auto& verbs = Verbs();
  const auto found =
      std::find_if(verbs.begin(), verbs.end(), [&](const Verb& verb) { return verb.name == name; });
  return found == verbs.end() ? nullptr : &*found;
}

std::string Usage() {
  std::string text = "Usage: plexus VERB [arguments]\n";
  for (const bool dds_tool : {false, true}) {
    text += dds_tool ? "\nDDS tools (any DDS application on the domain; docs/tools.md):\n"
                     : "\nVerbs:\n";
    std::size_t width = 0;  // of this section's calls, so that its summaries line up
    for (const Verb& verb : Verbs()) {
      if (verb.dds_tool == dds_tool) {
        width = std::max(width, verb.name.size() + 1 + verb.synopsis.size());
      }
    }
    for (const Verb& verb : Verbs()) {
      if (verb.dds_tool != dds_tool) continue;
      std::string call = verb.name + (verb.synopsis.empty() ? "" : " " + verb.synopsis);
      call.resize(width, ' ');
      text += "  " + call + "  " + verb.summary + "\n";
    }
  }
  return text +
         "\n`plexus VERB --help` describes each verb. Exit codes: 0 success, 1 failed (bad graph,\n"
         "component fault), 2 DDS or CAN bus error, 3 bad arguments.\n";
}

namespace {

std::string VersionText() {
  return "Plexus " PLEXUS_VERSION
         "\n"
         "  SDK ABI   " +
         std::to_string(PLEXUS_ABI_MAJOR) + "." + std::to_string(PLEXUS_ABI_MINOR) +
         "\n"
         "  Fast DDS  " FASTRTPS_VERSION_STR
         "\n"
         "  compiler  " PLEXUS_COMPILER_ID "\n";
}

}  // namespace

int VersionCommand(const std::vector<std::string>& argv) {
  auto arguments = ParseArguments(argv, {});
  if (!arguments.ok()) return Fail(arguments.status());
  if (arguments->help) {
    std::cout << FormatHelp("plexus version",
                            "Prints the Plexus release, the SDK ABI plugins are checked against, "
                            "the Fast DDS version\nand the compiler identification "
                            "(docs/sdk.md, \"ABI\"). `plexus --version` is the same.",
                            {});
    return kExitOk;
  }
  if (!arguments->positionals.empty()) {
    return Fail(kExitBadArguments,
                "version takes no arguments, not \"" + arguments->positionals[0] + "\"");
  }
  std::cout << VersionText();
  return kExitOk;
}

}  // namespace plexus::cli
