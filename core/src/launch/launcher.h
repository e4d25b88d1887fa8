// `plexus launch`'s processes: started in order, each in a process group of its own (so that a
// terminal's Ctrl-C reaches only the launcher, which stops them in order) with its output, stdout
// and stderr as one stream, written line by line after its name; restarted per policy after the
// delay; on SIGINT or SIGTERM stopped in reverse order, each with SIGINT and, past its stop
// timeout, SIGKILL. A process that fails for good (its policy allows no more restarts) stops the
// others the same way, since the system that was checked no longer runs.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "launch/system_spec.h"

namespace plexus::launch {

struct LaunchPlan {
  std::string name;
  std::vector<std::string> argv;  // argv[0] is the program's path
  RestartPolicy restart = RestartPolicy::kNever;
  int max_restarts = 0;
  TimeNs restart_delay_ns = 0;
  TimeNs stop_timeout_ns = 0;
};

// Exit codes of `plexus launch` beyond the verbs' common ones (docs/tools.md): 10 + the position
// (1-based, in file order) of the process that failed first, up to kExitLastProcessFailed.
inline constexpr int kExitProcessFailedBase = 10;
inline constexpr int kExitLastProcessFailed = 125;

struct LaunchOutput {
  std::FILE* lines = stdout;   // the processes' output, prefixed
  std::FILE* events = stderr;  // the launcher's own lines: started, ended, restarted, stopping
  bool colour = false;         // prefixes in colour (on a terminal)
};

// Runs `plans` until all have ended for good or a stop signal came and all are stopped; returns
// the exit code: 0 when every process ended cleanly (exit code 0, also when stopped), else the
// failed one's (kExitProcessFailedBase + position), the last event line naming it and how it
// ended. Installs handlers for SIGINT, SIGTERM and SIGCHLD.
int RunProcesses(const std::vector<LaunchPlan>& plans, const LaunchOutput& output);

}  // namespace plexus::launch
