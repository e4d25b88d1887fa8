#include "support/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>

namespace plexus::testing {

namespace {
using Clock = std::chrono::steady_clock;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv,
                           const std::vector<std::string>& environment) {
  int out_pipe[2];
  int err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error("pipe failed");
  }
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // A test that is killed (ctest's timeout) takes its programs with it: none is left running
    // on its DDS domain to meet the next run's.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    for (const std::string& entry : environment) putenv(const_cast<char*>(entry.c_str()));
    std::vector<char*> args;
    for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  out_fd_ = out_pipe[0];
  err_fd_ = err_pipe[0];
}

ChildProcess::~ChildProcess() {
  if (!done_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

void ChildProcess::Pump(int timeout_ms) {
  pollfd fds[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
  if (poll(fds, 2, timeout_ms) <= 0) return;
  char buffer[4096];
  for (int i = 0; i < 2; ++i) {
    if ((fds[i].revents & (POLLIN | POLLHUP)) == 0) continue;
    const ssize_t count = read(fds[i].fd, buffer, sizeof buffer);
    if (count > 0) (i == 0 ? result_.out : result_.err).append(buffer, static_cast<size_t>(count));
  }
}

bool ChildProcess::WaitFor(std::string ProcessResult::*stream, const std::string& text,
                           std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while ((result_.*stream).find(text) == std::string::npos) {
    if (done_ || Clock::now() >= deadline) return false;
    Pump(20);
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      // It ended: collect what is left and look one last time.
      for (int i = 0; i < 100; ++i) Pump(0);
      done_ = true;
      result_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      result_.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      return (result_.*stream).find(text) != std::string::npos;
    }
  }
  return true;
}

bool ChildProcess::WaitForStderr(const std::string& text, std::chrono::milliseconds timeout) {
  return WaitFor(&ProcessResult::err, text, timeout);
}

bool ChildProcess::WaitForStdout(const std::string& text, std::chrono::milliseconds timeout) {
  return WaitFor(&ProcessResult::out, text, timeout);
}

void ChildProcess::Signal(int signal) {
  if (!done_) kill(pid_, signal);
}

ProcessResult ChildProcess::Wait(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!done_) {
    Pump(20);
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      done_ = true;
      result_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      result_.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    } else if (Clock::now() >= deadline) {
      kill(pid_, SIGKILL);
    }
  }
  // Drain the pipes: the writer ends are closed now, so reads end at EOF.
  for (int fd : {out_fd_, err_fd_}) {
    char buffer[4096];
    ssize_t count;
    while ((count = read(fd, buffer, sizeof buffer)) > 0) {
      (fd == out_fd_ ? result_.out : result_.err).append(buffer, static_cast<size_t>(count));
    }
  }
  return result_;
}

ProcessResult RunProcess(const std::vector<std::string>& argv,
                         const std::vector<std::string>& environment,
                         std::chrono::milliseconds timeout) {
  ChildProcess child(argv, environment);
  return child.Wait(timeout);
}

}  // namespace plexus::testing
