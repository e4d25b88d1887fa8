#include "support/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace plexus::testing {

namespace {
using Clock = std::chrono::steady_clock;

// Every child that still has a pipe open. Waiting on one child drains them all: a child whose
// pipe nobody reads blocks in write() once 64 KiB are buffered, and a host blocked there stops
// doing what the test waits for from another child.
std::vector<ChildProcess*>& LiveChildren() {
  static std::vector<ChildProcess*> children;
  return children;
}
}  // namespace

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
  LiveChildren().push_back(this);
}

ChildProcess::~ChildProcess() {
  std::vector<ChildProcess*>& children = LiveChildren();
  children.erase(std::remove(children.begin(), children.end(), this), children.end());
  if (!done_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

void ChildProcess::Pump(int timeout_ms) {
  // Two entries per child; a closed pipe's fd is -1, which poll() skips.
  std::vector<pollfd> fds;
  std::vector<std::pair<int*, std::string*>> sinks;
  for (ChildProcess* child : LiveChildren()) {
    fds.push_back({child->out_fd_, POLLIN, 0});
    sinks.emplace_back(&child->out_fd_, &child->result_.out);
    fds.push_back({child->err_fd_, POLLIN, 0});
    sinks.emplace_back(&child->err_fd_, &child->result_.err);
  }
  if (poll(fds.data(), fds.size(), timeout_ms) <= 0) return;
  char buffer[4096];
  for (std::size_t i = 0; i < fds.size(); ++i) {
    if ((fds[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
    const ssize_t count = read(fds[i].fd, buffer, sizeof buffer);
    if (count > 0) {
      sinks[i].second->append(buffer, static_cast<size_t>(count));
    } else if (count == 0) {
      // End of file: every writer has closed it. Closing ours keeps poll() from reporting it
      // again at once, which would turn the waits into a busy loop.
      close(fds[i].fd);
      *sinks[i].first = -1;
    }
  }
}

bool ChildProcess::WaitFor(std::string ProcessResult::*stream, const std::string& text,
                           std::chrono::milliseconds timeout, std::size_t from) {
  const auto deadline = Clock::now() + timeout;
  while ((result_.*stream).find(text, from) == std::string::npos) {
    if (done_ || Clock::now() >= deadline) return false;
    Pump(20);
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      // It ended: collect what is left and look one last time.
      DrainToEnd();
      done_ = true;
      result_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      result_.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      return (result_.*stream).find(text, from) != std::string::npos;
    }
  }
  return true;
}

bool ChildProcess::WaitForStderr(const std::string& text, std::chrono::milliseconds timeout,
                                 std::size_t from) {
  return WaitFor(&ProcessResult::err, text, timeout, from);
}

bool ChildProcess::WaitForStdout(const std::string& text, std::chrono::milliseconds timeout,
                                 std::size_t from) {
  return WaitFor(&ProcessResult::out, text, timeout, from);
}

void ChildProcess::Signal(int signal) {
  if (!done_) kill(pid_, signal);
}

ProcessResult ChildProcess::Wait(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  // Until the child has ended and its pipes are at end of file: a program it started may hold
  // them still, and what that program writes belongs to this child's output. At the deadline a
  // running child is killed; pipes held open longer than that are left.
  while (!done_ || out_fd_ >= 0 || err_fd_ >= 0) {
    if (Clock::now() >= deadline) {
      if (done_) break;
      kill(pid_, SIGKILL);
    }
    Pump(20);
    int status = 0;
    if (!done_ && waitpid(pid_, &status, WNOHANG) == pid_) {
      done_ = true;
      result_.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      result_.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    }
  }
  DrainToEnd();
  return result_;
}

void ChildProcess::DrainToEnd() {
  // The child has ended, so its pipes end at EOF, unless a program it started still holds them:
  // then what is buffered is read and the rest is left to later pumps.
  for (int* fd : {&out_fd_, &err_fd_}) {
    std::string& sink = fd == &out_fd_ ? result_.out : result_.err;
    char buffer[4096];
    while (*fd >= 0) {
      pollfd entry{*fd, POLLIN, 0};
      if (poll(&entry, 1, 0) <= 0) break;
      const ssize_t count = read(*fd, buffer, sizeof buffer);
      if (count <= 0) {
        close(*fd);
        *fd = -1;
        break;
      }
      sink.append(buffer, static_cast<size_t>(count));
    }
  }
}

ProcessResult RunProcess(const std::vector<std::string>& argv,
                         const std::vector<std::string>& environment,
                         std::chrono::milliseconds timeout) {
  ChildProcess child(argv, environment);
  return child.Wait(timeout);
}

}  // namespace plexus::testing
