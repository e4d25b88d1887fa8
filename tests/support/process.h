// Running a program as a child process in tests: real processes, real signals, real pipes.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace plexus::testing {

struct ProcessResult {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;      // the signal that ended it, or 0
  std::string out;     // everything it wrote to stdout
  std::string err;     // ... and to stderr
};

// Runs `argv` to completion (at most `timeout`; then SIGKILL and exit_code -1) and captures its
// output. `environment` entries ("NAME=value") are added to the test's own environment.
ProcessResult RunProcess(const std::vector<std::string>& argv,
                         const std::vector<std::string>& environment = {},
                         std::chrono::milliseconds timeout = std::chrono::seconds(60));

// A child running in the background, for tests that signal it or run two at once. Waiting on one
// child reads the pipes of every live child, so none blocks on a full pipe meanwhile; use them
// from one thread.
class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv,
               const std::vector<std::string>& environment = {});
  ~ChildProcess();  // kills the child if it still runs
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Reads the child's stderr (stdout) until it contains `text` past its first `from` characters
  // (to wait for a line that repeats), the child ends or `timeout` passes; true if it does.
  bool WaitForStderr(const std::string& text, std::chrono::milliseconds timeout,
                     std::size_t from = 0);
  bool WaitForStdout(const std::string& text, std::chrono::milliseconds timeout,
                     std::size_t from = 0);
  // What the child wrote so far.
  const std::string& out() const { return result_.out; }
  const std::string& err() const { return result_.err; }
  void Signal(int signal);
  pid_t pid() const { return pid_; }
  // Waits for the child to end (SIGKILL after `timeout`) and collects the rest of its output.
  ProcessResult Wait(std::chrono::milliseconds timeout = std::chrono::seconds(60));

 private:
  // Reads what any live child wrote, waiting at most `timeout_ms` for something to read.
  static void Pump(int timeout_ms);
  // Reads what this child left in its pipes once it has ended.
  void DrainToEnd();
  bool WaitFor(std::string ProcessResult::*stream, const std::string& text,
               std::chrono::milliseconds timeout, std::size_t from);

  pid_t pid_ = -1;
  int out_fd_ = -1;
  int err_fd_ = -1;
  ProcessResult result_;
  bool done_ = false;
};

}  // namespace plexus::testing
