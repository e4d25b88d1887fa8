// The plexus verbs. Each takes its arguments after the verb and returns the process exit code
// (cli/arguments.h), printing results on stdout and problems on stderr.
#pragma once

#include <string>
#include <vector>

namespace plexus::cli {

int RunCommand(const std::vector<std::string>& arguments);
int CheckCommand(const std::vector<std::string>& arguments);
// `words` checked as `plexus run GRAPH` takes them after the graph (cli/commands.cpp).
struct RunArguments {
  std::string problem;                 // empty: none
  std::vector<std::string> overrides;  // the --set values
  std::vector<std::string> plugins;    // the --plugin values
  bool dds = true;                     // no --no-dds
};
RunArguments CheckRunArguments(const std::vector<std::string>& words);
// cli/launch_command.cpp: `plexus launch SYSTEM`, and `plexus check` of a system file.
int LaunchCommand(const std::vector<std::string>& arguments);
int CheckSystemCommand(const std::string& path, const std::vector<std::string>& plugins);
bool IsSystemFile(const std::string& path);
int PluginsCommand(const std::vector<std::string>& arguments);
// cli/test_command.cpp
int TestCommand(const std::vector<std::string>& arguments);
// cli/new_command.cpp
int NewCommand(const std::vector<std::string>& arguments);
// The DDS tools (docs/tools.md): cli/topic_command.cpp, cli/node_command.cpp,
// cli/record_command.cpp (record, record info), cli/play_command.cpp.
int TopicCommand(const std::vector<std::string>& arguments);
int NodeCommand(const std::vector<std::string>& arguments);
int GraphCommand(const std::vector<std::string>& arguments);
int RecordCommand(const std::vector<std::string>& arguments);
int PlayCommand(const std::vector<std::string>& arguments);
// cli/interface_command.cpp
extern const std::vector<std::string> kInterfaceVerbs;
int InterfaceCommand(const std::vector<std::string>& arguments);
// cli/verbs.cpp: the Plexus release, SDK ABI, Fast DDS version and compiler.
int VersionCommand(const std::vector<std::string>& arguments);
// cli/completion.cpp: `plexus __complete WORD...`, for the bash completion script.
int CompleteCommand(const std::vector<std::string>& words);
// cli/security_command.cpp: DDS Security's keystore and a system's enclaves.
extern const std::vector<std::string> kSecurityVerbs;
int SecurityCommand(const std::vector<std::string>& arguments);
// cli/param_command.cpp
int ParamCommand(const std::vector<std::string>& arguments);

}  // namespace plexus::cli
