// The helper programs of a test (<launch>, docs/testing.md): each started before the graph with
// its output going to a log file in the test's temporary directory, optionally waited for until it
// prints its ready text, and stopped (SIGTERM, then SIGKILL) when the test ends. Errors name the
// <launch> line and say what the program printed.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "testrun/test_spec.h"

namespace plexus::testrun {

// A directory of its own for one test ({tmp}), removed with everything in it on destruction.
class TemporaryDirectory {
 public:
  TemporaryDirectory();  // under the system's temporary directory ($TMPDIR, else /tmp)
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

  // Empty when it could not be made (`error` says why).
  const std::string& path() const { return path_; }
  const std::string& error() const { return error_; }

 private:
  std::string path_;
  std::string error_;
};

// `text` with every "{tmp}" replaced by `directory`.
std::string ReplaceTemporaryDirectory(std::string text, const std::string& directory);

// The directory of the running executable (where `plexus` finds the programs it launches).
std::string ExecutableDirectory();

class LaunchedPrograms {
 public:
  // Programs given by a bare name are looked up in `program_directory`; logs go to
  // `log_directory`.
  LaunchedPrograms(std::string program_directory, std::string log_directory);
  ~LaunchedPrograms();  // stops whatever still runs
  LaunchedPrograms(const LaunchedPrograms&) = delete;
  LaunchedPrograms& operator=(const LaunchedPrograms&) = delete;

  // Starts `launch` (its {tmp} already replaced) and waits for its ready text; false, with the
  // reason in `errors`, when it cannot run, exits first or stays silent past the timeout.
  bool Start(const LaunchSpec& launch, std::vector<Diagnostic>& errors);
  // Stops every program; one that had already failed (a non-zero exit code or a signal of its
  // own) is an error: the test's helper broke during the run.
  void StopAll(std::vector<Diagnostic>& errors);

 private:
  struct Program {
    LaunchSpec launch;
    pid_t pid = -1;
    std::string log_path;
  };
  // Ends `program` (if it still runs); returns its wait status if it had ended by itself.
  std::optional<int> Stop(Program& program);

  std::string program_directory_;
  std::string log_directory_;
  std::vector<Program> programs_;
};

}  // namespace plexus::testrun
