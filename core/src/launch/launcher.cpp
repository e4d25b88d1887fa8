#include "launch/launcher.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>

#include "util/text_distance.h"
#include "util/wait_status.h"

namespace plexus::launch {

namespace {

using Clock = std::chrono::steady_clock;
using util::DescribeWaitStatus;
using util::Quoted;

// A line longer than this is written in pieces rather than held whole.
constexpr std::size_t kMaxLine = 64 * 1024;
// How long the output of an ended process is read on: a program it started may hold the pipe.
constexpr auto kDrainLimit = std::chrono::seconds(1);

// The handlers' only job: wake the loop. The signal number is the byte written.
int signal_pipe[2] = {-1, -1};
void OnSignal(int signal) {
  const int saved_errno = errno;
  const unsigned char byte = static_cast<unsigned char>(signal);
  [[maybe_unused]] const ssize_t written = write(signal_pipe[1], &byte, 1);
  errno = saved_errno;
}

void InstallSignals() {
  if (signal_pipe[0] < 0 && pipe2(signal_pipe, O_CLOEXEC | O_NONBLOCK) != 0) signal_pipe[0] = -1;
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (int signal : {SIGINT, SIGTERM, SIGCHLD}) sigaction(signal, &action, nullptr);
}

Clock::duration Nanoseconds(TimeNs ns) { return std::chrono::nanoseconds(ns); }

class Launcher {
 public:
  Launcher(const std::vector<LaunchPlan>& plans, const LaunchOutput& output) : output_(output) {
    for (const LaunchPlan& plan : plans) {
      processes_.push_back({.plan = &plan});
      width_ = std::max(width_, plan.name.size());
    }
  }

  int Run() {
    InstallSignals();
    for (Process& process : processes_) Start(process);
    while (!stop_requested_ && !failure_ && !AllDone()) Wait(NextRestart());
    if (stop_requested_) {
      Event("stopping %zu process%s in reverse order", Running(), Running() == 1 ? "" : "es");
    } else if (failure_) {
      Event("process \"%s\" failed for good; stopping the others in reverse order",
            failure_->plan->name.c_str());
    }
    StopAll();
    if (failure_ == nullptr) {
      Event("all %zu processes ended cleanly", processes_.size());
      return 0;
    }
    const std::size_t position = static_cast<std::size_t>(failure_ - processes_.data()) + 1;
    Event("failed: process \"%s\" (the %zu%s in the system file) %s%s; exit code %d",
          failure_->plan->name.c_str(), position, Ordinal(position), failure_->how.c_str(),
          RestartsSuffix(*failure_).c_str(), ExitCode(position));
    return ExitCode(position);
  }

 private:
  enum class State { kRunning, kRestartDue, kDone };
  struct Process {
    const LaunchPlan* plan = nullptr;
    State state = State::kDone;
    pid_t pid = -1;
    int output = -1;  // the read end of its stdout and stderr
    std::string partial;
    int restarts = 0;
    Clock::time_point restart_at;
    std::string how;  // how it failed
  };

  static int ExitCode(std::size_t position) {
    return static_cast<int>(
        std::min<std::size_t>(kExitProcessFailedBase + position, kExitLastProcessFailed));
  }
  static const char* Ordinal(std::size_t n) {
    if (n % 100 >= 11 && n % 100 <= 13) return "th";
    return n % 10 == 1 ? "st" : n % 10 == 2 ? "nd" : n % 10 == 3 ? "rd" : "th";
  }
  static std::string RestartsSuffix(const Process& process) {
    if (process.restarts == 0) return "";
    return " after " + std::to_string(process.restarts) + " restart" +
           (process.restarts == 1 ? "" : "s");
  }

  template <typename... Args>
  void Event(const char* format, Args... args) {
    std::fflush(output_.lines);
    std::fprintf(output_.events, "plexus launch: ");
    std::fprintf(output_.events, format, args...);
    std::fprintf(output_.events, "\n");
    std::fflush(output_.events);
  }

  bool AllDone() const {
    return std::all_of(processes_.begin(), processes_.end(),
                       [](const Process& process) { return process.state == State::kDone; });
  }
  std::size_t Running() const {
    return static_cast<std::size_t>(
        std::count_if(processes_.begin(), processes_.end(),
                      [](const Process& process) { return process.state == State::kRunning; }));
  }
  std::optional<Clock::time_point> NextRestart() const {
    std::optional<Clock::time_point> next;
    for (const Process& process : processes_) {
      if (process.state == State::kRestartDue && (!next || process.restart_at < *next)) {
        next = process.restart_at;
      }
    }
    return next;
  }

  void Start(Process& process) {
    const LaunchPlan& plan = *process.plan;
    // Everything the child needs is made before fork(): after it, only async-signal-safe calls.
    std::vector<std::string> words = plan.argv;
    std::vector<char*> argv;
    for (std::string& word : words) argv.push_back(word.data());
    argv.push_back(nullptr);
    int pipe_ends[2];
    const int input = open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (input < 0 || pipe2(pipe_ends, O_CLOEXEC) != 0) {
      if (input >= 0) close(input);
      Fail(process, std::string("could not be started: ") + std::strerror(errno));
      return;
    }
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid == 0) {
      // A group of its own: the terminal's Ctrl-C reaches the launcher only, which stops the
      // processes in order; and if the launcher dies, so do they.
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(128 + SIGTERM);
      struct sigaction defaults {};
      defaults.sa_handler = SIG_DFL;
      for (int signal : {SIGINT, SIGTERM, SIGCHLD}) sigaction(signal, &defaults, nullptr);
      dup2(input, STDIN_FILENO);
      dup2(pipe_ends[1], STDOUT_FILENO);
      dup2(pipe_ends[1], STDERR_FILENO);
      execv(argv[0], argv.data());
      const char* reason = std::strerror(errno);
      const char prefix[] = "exec failed: ";
      (void)!write(STDERR_FILENO, prefix, sizeof prefix - 1);
      (void)!write(STDERR_FILENO, reason, std::strlen(reason));
      _exit(127);
    }
    const int fork_errno = errno;
    close(input);
    close(pipe_ends[1]);
    if (pid < 0) {
      close(pipe_ends[0]);
      Fail(process, std::string("could not be started: ") + std::strerror(fork_errno));
      return;
    }
    setpgid(pid, pid);  // also here: the child may not have run yet when it is signalled
    fcntl(pipe_ends[0], F_SETFL, O_NONBLOCK);
    process.pid = pid;
    process.output = pipe_ends[0];
    process.state = State::kRunning;
    Event("started \"%s\" (pid %d): %s", plan.name.c_str(), static_cast<int>(pid),
          util::Join(plan.argv, " ").c_str());
  }

  void Fail(Process& process, std::string how) {
    process.state = State::kDone;
    process.how = std::move(how);
    if (failure_ == nullptr) failure_ = &process;
  }

  // "name  | ", aligned, in colour on a terminal.
  void WriteLine(const Process& process, std::string_view line) {
    static constexpr const char* kColours[] = {"\033[36m", "\033[33m", "\033[32m",
                                               "\033[35m", "\033[34m", "\033[31m"};
    const std::size_t index = static_cast<std::size_t>(&process - processes_.data());
    std::string prefix = process.plan->name;
    prefix.resize(width_, ' ');
    if (output_.colour) {
      std::fprintf(output_.lines, "%s%s |\033[0m %.*s\n", kColours[index % 6], prefix.c_str(),
                   static_cast<int>(line.size()), line.data());
    } else {
      std::fprintf(output_.lines, "%s | %.*s\n", prefix.c_str(), static_cast<int>(line.size()),
                   line.data());
    }
  }

  // Reads what `process` wrote; false at the end of its output.
  bool Read(Process& process) {
    char buffer[4096];
    for (;;) {
      const ssize_t count = read(process.output, buffer, sizeof buffer);
      if (count < 0 && errno == EINTR) continue;
      if (count < 0) return errno == EAGAIN;
      if (count == 0) {
        if (!process.partial.empty()) WriteLine(process, process.partial);
        process.partial.clear();
        return false;
      }
      process.partial.append(buffer, static_cast<std::size_t>(count));
      std::size_t begin = 0;
      for (std::size_t end; (end = process.partial.find('\n', begin)) != std::string::npos;
           begin = end + 1) {
        WriteLine(process, std::string_view(process.partial).substr(begin, end - begin));
      }
      process.partial.erase(0, begin);
      if (process.partial.size() >= kMaxLine) {
        WriteLine(process, process.partial);
        process.partial.clear();
      }
      std::fflush(output_.lines);
    }
  }

  // Waits for output, a signal or `until`, and handles what came.
  void Wait(std::optional<Clock::time_point> until) {
    std::vector<pollfd> fds{{signal_pipe[0], POLLIN, 0}};
    std::vector<Process*> readers;
    for (Process& process : processes_) {
      if (process.output < 0) continue;
      fds.push_back({process.output, POLLIN, 0});
      readers.push_back(&process);
    }
    int timeout_ms = -1;
    if (until) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(*until - Clock::now());
      timeout_ms = static_cast<int>(std::max<std::int64_t>(0, left.count()));
    }
    poll(fds.data(), fds.size(), timeout_ms);
    unsigned char signals[64];
    for (ssize_t count; (count = read(signal_pipe[0], signals, sizeof signals)) > 0;) {
      for (ssize_t i = 0; i < count; ++i) {
        if (signals[i] == SIGINT || signals[i] == SIGTERM) OnStopSignal(signals[i]);
      }
    }
    for (std::size_t i = 0; i < readers.size(); ++i) {
      if (fds[i + 1].revents != 0 && !Read(*readers[i])) CloseOutput(*readers[i]);
    }
    Reap();
    for (Process& process : processes_) {
      if (!stopping_ && process.state == State::kRestartDue && Clock::now() >= process.restart_at) {
        ++process.restarts;
        Event("restarting \"%s\" (restart %d of at most %d)", process.plan->name.c_str(),
              process.restarts, process.plan->max_restarts);
        Start(process);
      }
    }
  }

  void OnStopSignal(int signal) {
    if (!stop_requested_) {
      stop_requested_ = true;
      Event("got SIG%s", sigabbrev_np(signal));
      return;
    }
    // A second one: whatever still runs is killed at once.
    Event("second interrupt: killing what still runs");
    for (Process& process : processes_) {
      if (process.state == State::kRunning) kill(-process.pid, SIGKILL);
    }
  }

  void CloseOutput(Process& process) {
    if (process.output >= 0) close(process.output);
    process.output = -1;
  }

  // Collects every process that has ended and decides what follows.
  void Reap() {
    for (Process& process : processes_) {
      if (process.state != State::kRunning) continue;
      int status = 0;
      if (waitpid(process.pid, &status, WNOHANG) != process.pid) continue;
      Ended(process, status);
    }
  }

  // After `process` ended with `status`: the rest of its output, then its restart or its end.
  void Ended(Process& process, int status) {
    // What it left running in its group goes with it; its output is read to the end.
    kill(-process.pid, SIGKILL);
    const auto drain_until = Clock::now() + kDrainLimit;
    while (process.output >= 0 && Clock::now() < drain_until) {
      pollfd fd{process.output, POLLIN, 0};
      poll(&fd, 1, 50);
      if (!Read(process)) CloseOutput(process);
    }
    CloseOutput(process);
    process.pid = -1;
    const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    const std::string how = DescribeWaitStatus(status);
    const LaunchPlan& plan = *process.plan;
    const bool wants_restart = plan.restart == RestartPolicy::kAlways ||
                               (plan.restart == RestartPolicy::kOnFailure && !clean);
    if (!stopping_ && wants_restart && process.restarts < plan.max_restarts) {
      Event("\"%s\" %s; restarting it in %g ms (restart=\"%s\")", plan.name.c_str(), how.c_str(),
            static_cast<double>(plan.restart_delay_ns) / 1e6, RestartPolicyName(plan.restart));
      process.state = State::kRestartDue;
      process.restart_at = Clock::now() + Nanoseconds(plan.restart_delay_ns);
      return;
    }
    Event("\"%s\" %s%s", plan.name.c_str(), how.c_str(),
          wants_restart && !stopping_ ? " (no restarts left)" : "");
    if (clean) {
      process.state = State::kDone;
    } else {
      Fail(process, how);
    }
  }

  // In reverse file order, one after the other: SIGINT to its group, SIGKILL past its timeout.
  void StopAll() {
    stopping_ = true;
    for (auto it = processes_.rbegin(); it != processes_.rend(); ++it) {
      Process& process = *it;
      if (process.state == State::kRestartDue) process.state = State::kDone;
      if (process.state != State::kRunning) continue;
      Event("stopping \"%s\" (SIGINT)", process.plan->name.c_str());
      kill(-process.pid, SIGINT);
      const auto deadline = Clock::now() + Nanoseconds(process.plan->stop_timeout_ns);
      while (process.state == State::kRunning && Clock::now() < deadline) Wait(deadline);
      if (process.state != State::kRunning) continue;
      Event("\"%s\" did not stop within its stop_timeout_ms (%g ms): SIGKILL",
            process.plan->name.c_str(), static_cast<double>(process.plan->stop_timeout_ns) / 1e6);
      kill(-process.pid, SIGKILL);
      int status = 0;
      waitpid(process.pid, &status, 0);
      Ended(process, status);
      process.how = "did not stop within stop_timeout_ms and " + process.how;
    }
  }

  const LaunchOutput& output_;
  std::vector<Process> processes_;
  std::size_t width_ = 0;
  bool stop_requested_ = false;  // by SIGINT or SIGTERM
  bool stopping_ = false;        // no more restarts
  Process* failure_ = nullptr;
};

}  // namespace

int RunProcesses(const std::vector<LaunchPlan>& plans, const LaunchOutput& output) {
  return Launcher(plans, output).Run();
}

}  // namespace plexus::launch
