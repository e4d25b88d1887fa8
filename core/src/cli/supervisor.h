// `plexus run`'s supervisor: what keeps the robot safe when the host process itself dies (a
// segfault, an abort, SIGKILL, the out-of-memory killer), which no code inside it can catch.
//
// The run forks before anything starts. The child is the host, as without a supervisor, except
// that its executor says in a page of shared memory which component it is stepping
// (step_record.h) and how far the run has come. The parent is the supervisor: it forwards
// SIGINT, SIGTERM and SIGHUP to the host (which runs in a process group of its own, so that a
// terminal's Ctrl-C reaches it once), holds standby DDS writers for every exported output that
// declares a safe value (runtime/standby_writers.h), and waits. When the host ends without having
// written its safe values itself, the supervisor writes out the log lines the host queued but
// never wrote (its log queue is in shared memory too), publishes the safe values, says how the
// host died and which component was stepping, and exits with the host's status (128 + the
// signal, as a shell says).
#pragma once

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "graph/graph_spec.h"
#include "graph/validator.h"
#include "plexus/result.h"
#include "runtime/plugin_loader.h"
#include "runtime/standby_writers.h"
#include "step_record.h"

namespace plexus::cli {

// How far the host has come; a host that dies before kShutDown has not written its safe values.
enum class HostPhase : int { kStarting, kRunning, kShuttingDown, kShutDown };

// Shared between the host and its supervisor (MAP_SHARED): atomics only.
struct SupervisedPage {
  internal::StepRecord record;
  std::atomic<int> phase{static_cast<int>(HostPhase::kStarting)};
};

// The host gets this signal when its supervisor process ends (PR_SET_PDEATHSIG), maybe more
// than once: its handler stops the run in order, like a first Ctrl-C.
constexpr int kSupervisorGoneSignal = SIGUSR2;

class Supervisor {
 public:
  // Before the fork: the safe values of `resolved`'s exported outputs, from instances of the
  // components made for that (their constructors only run).
  static Result<std::unique_ptr<Supervisor>> Prepare(const graph::GraphSpec& graph,
                                                     const graph::ResolvedGraph& resolved,
                                                     const internal::PluginCatalog& catalog,
                                                     int domain_id,
                                                     const internal::SecuritySpec& security);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // No output declares a safe value: there is nothing to supervise.
  bool empty() const { return topics_.empty(); }

  // Forks. In the host (the child) returns -1; in the supervisor, runs it until the host has
  // ended and returns the exit code for the process.
  int ForkAndSupervise();

  // The host's side.
  internal::StepRecord* step_record() { return &page_->record; }
  // The supervisor has ended (the host was re-parented): the host should stop.
  bool SupervisorGone() const { return getppid() != supervisor_pid_; }
  void SetPhase(HostPhase phase) { page_->phase.store(static_cast<int>(phase)); }

 private:
  Supervisor() = default;
  int Supervise(pid_t host);
  std::string DescribeDeath(pid_t host, int status) const;

  std::string graph_name_;
  int domain_id_ = 0;
  internal::DiscoverySpec discovery_;
  internal::SecuritySpec security_;
  pid_t supervisor_pid_ = 0;
  SupervisedPage* page_ = nullptr;
  // The host's log queue (LogService::UseSharedQueue), read after a crash.
  void* log_queue_ = nullptr;
  // The instances whose safe values are published; their components are never configured.
  std::vector<std::unique_ptr<internal::ComponentInstance>> instances_;
  std::vector<internal::StandbyTopic> topics_;
  // "component "pid" (std/Pid)" for each index of the host's schedule.
  std::vector<std::string> scheduled_;
};

}  // namespace plexus::cli
