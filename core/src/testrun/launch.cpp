#include "testrun/launch.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "util/text_distance.h"
#include "util/wait_status.h"

namespace plexus::testrun {

namespace {

using Clock = std::chrono::steady_clock;
using util::DescribeWaitStatus;
using util::Quoted;

constexpr auto kPollInterval = std::chrono::milliseconds(10);
// How long a program has to end after SIGTERM before it gets SIGKILL.
constexpr auto kTerminateGrace = std::chrono::seconds(2);
// Output quoted in an error: the end, where a failing program says why.
constexpr std::size_t kQuotedOutputLimit = 2000;

std::string ReadLog(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Printed(const std::string& output) {
  if (output.empty()) return "it printed nothing";
  const bool cut = output.size() > kQuotedOutputLimit;
  return std::string("it printed") + (cut ? " (the end)" : "") + ":\n" +
         output.substr(cut ? output.size() - kQuotedOutputLimit : 0);
}

// Whether `pid` has exited, without reaping it: until it is reaped its ID cannot be reused, so
// its process group (what it started) can still be killed safely.
bool HasExited(pid_t pid) {
  siginfo_t info{};
  return waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == pid;
}

// Kills what is left of the process group `pid` leads, then reaps the leader: its status.
int KillGroupAndReap(pid_t pid) {
  kill(-pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

}  // namespace

TemporaryDirectory::TemporaryDirectory() {
  std::error_code failed;
  std::string pattern =
      (std::filesystem::temp_directory_path(failed) / "plexus-test-XXXXXX").string();
  if (failed) {
    error_ = "no temporary directory: " + failed.message();
    return;
  }
  if (mkdtemp(pattern.data()) == nullptr) {
    error_ = "cannot make " + pattern + ": " + std::strerror(errno);
    return;
  }
  path_ = pattern;
}

TemporaryDirectory::~TemporaryDirectory() {
  if (path_.empty()) return;
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::string ReplaceTemporaryDirectory(std::string text, const std::string& directory) {
  for (std::size_t at = text.find(kTemporaryDirectoryMarker); at != std::string::npos;
       at = text.find(kTemporaryDirectoryMarker, at + directory.size())) {
    text.replace(at, kTemporaryDirectoryMarker.size(), directory);
  }
  return text;
}

std::string ExecutableDirectory() {
  std::error_code failed;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", failed);
  return failed ? std::string() : executable.parent_path().string();
}

LaunchedPrograms::LaunchedPrograms(std::string program_directory, std::string log_directory)
    : program_directory_(std::move(program_directory)), log_directory_(std::move(log_directory)) {}

LaunchedPrograms::~LaunchedPrograms() {
  for (Program& program : programs_) Stop(program);
}

bool LaunchedPrograms::Start(const LaunchSpec& launch, std::vector<Diagnostic>& errors) {
  const std::string what = "<launch name=" + Quoted(launch.name) + ">";
  const auto fail = [&](std::string message) {
    errors.push_back({launch.where, what + ": " + std::move(message)});
    return false;
  };
  const bool bare = launch.program.find('/') == std::string::npos;
  const std::string path =
      bare ? (std::filesystem::path(program_directory_) / launch.program).string() : launch.program;
  if (!std::filesystem::is_regular_file(path)) {
    return fail("program " + Quoted(launch.program) + " does not exist (" +
                (bare ? "a bare name is looked up next to the plexus executable, in " +
                            program_directory_ + "; else give a path"
                      : "looked for " + path) +
                ")");
  }
  if (access(path.c_str(), X_OK) != 0) {
    return fail("program " + path + " is not executable: " + std::strerror(errno));
  }
  Program program{
      .launch = launch,
      .log_path = (std::filesystem::path(log_directory_) / (launch.name + ".log")).string()};
  // Everything the child needs is made before fork(): after it, only async-signal-safe calls.
  std::vector<std::string> words = {path};
  words.insert(words.end(), launch.args.begin(), launch.args.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  const int log = open(program.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int input = open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (log < 0 || input < 0) {
    const std::string reason = std::strerror(errno);
    if (log >= 0) close(log);
    if (input >= 0) close(input);
    return fail("cannot open " + program.log_path + " for its output: " + reason);
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // Its own process group, so that stopping it also stops what it started (sh -c ...).
    setpgid(0, 0);
    // That group no longer gets the terminal's SIGINT: if plexus test dies (Ctrl-C, a CI
    // timeout's SIGKILL), the kernel stops the helper instead of leaving it holding a PTY. (The
    // signal follows the forking thread: launches run on the thread that runs the test.)
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(128 + SIGTERM);  // the parent died before prctl took effect
    dup2(input, STDIN_FILENO);
    dup2(log, STDOUT_FILENO);
    dup2(log, STDERR_FILENO);
    execv(argv[0], argv.data());
    const char* reason = std::strerror(errno);
    const char prefix[] = "exec failed: ";
    (void)!write(STDERR_FILENO, prefix, sizeof prefix - 1);
    (void)!write(STDERR_FILENO, reason, std::strlen(reason));
    _exit(127);
  }
  const int fork_errno = errno;
  close(log);
  close(input);
  if (pid < 0) return fail(std::string("cannot start a process: ") + std::strerror(fork_errno));
  setpgid(pid, pid);  // also here: the child may not have run yet when we signal it
  program.pid = pid;
  programs_.push_back(program);
  Program& started = programs_.back();
  if (launch.ready.empty()) return true;

  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(launch.ready_timeout_s));
  for (;;) {
    // Exit checked before the output is read, so that the output of an ended program is all of
    // it. A program that printed its ready text is ready even if it has ended since (a starter
    // that leaves a server running): whether it ended well is judged when it is stopped, so the
    // verdict does not depend on when this loop looked.
    const bool exited = HasExited(pid);
    const std::string output = ReadLog(started.log_path);
    if (output.find(launch.ready) != std::string::npos) return true;
    if (exited) {
      started.pid = -1;
      const int status = KillGroupAndReap(pid);
      return fail(path + " " + DescribeWaitStatus(status) + " before printing " +
                  Quoted(launch.ready) + "; " + Printed(output));
    }
    if (Clock::now() >= deadline) {
      return fail(path + " did not print " + Quoted(launch.ready) + " within " +
                  FormatParameterValue(launch.ready_timeout_s) + " s (ready_timeout); " +
                  Printed(output));
    }
    std::this_thread::sleep_for(kPollInterval);
  }
}

std::optional<int> LaunchedPrograms::Stop(Program& program) {
  if (program.pid < 0) return std::nullopt;
  const pid_t pid = program.pid;
  program.pid = -1;
  const bool ended_by_itself = HasExited(pid);
  if (!ended_by_itself) {
    kill(-pid, SIGTERM);
    const auto deadline = Clock::now() + kTerminateGrace;
    while (Clock::now() < deadline && !HasExited(pid)) std::this_thread::sleep_for(kPollInterval);
  }
  // Whatever the helper started goes with it, even when the helper itself is gone.
  const int status = KillGroupAndReap(pid);
  return ended_by_itself ? std::optional<int>(status) : std::nullopt;
}

void LaunchedPrograms::StopAll(std::vector<Diagnostic>& errors) {
  for (Program& program : programs_) {
    const std::optional<int> status = Stop(program);
    if (!status || (WIFEXITED(*status) && WEXITSTATUS(*status) == 0)) continue;
    errors.push_back({program.launch.where, "<launch name=" + Quoted(program.launch.name) +
                                                ">: " + program.launch.program + " " +
                                                DescribeWaitStatus(*status) + " during the test; " +
                                                Printed(ReadLog(program.log_path))});
  }
  programs_.clear();
}

}  // namespace plexus::testrun
