#include "cli/supervisor.h"

#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>

#include "component_access.h"
#include "log_service.h"

namespace plexus::cli {

namespace {

std::atomic<pid_t> supervised_host{0};

void ForwardSignal(int signal) {
  const int saved_errno = errno;
  if (const pid_t host = supervised_host.load(); host > 0) kill(host, signal);
  errno = saved_errno;
}

// How long the supervisor keeps writing the safe values: readers that match its writers late, or
// read best effort, get them within this.
constexpr TimeNs kRepeatSafeValues = kNsPerSecond / 2;

const char* PhaseName(int phase) {
  switch (static_cast<HostPhase>(phase)) {
    case HostPhase::kStarting:
      return "while it started (configuring and activating components)";
    case HostPhase::kRunning:
      return "while it ran";
    case HostPhase::kShuttingDown:
      return "while it shut down";
    case HostPhase::kShutDown:
      return "after its shutdown";
  }
  return "";
}

}  // namespace

Result<std::unique_ptr<Supervisor>> Supervisor::Prepare(const graph::GraphSpec& graph,
                                                        const graph::ResolvedGraph& resolved,
                                                        const internal::PluginCatalog& catalog,
                                                        int domain_id,
                                                        const internal::SecuritySpec& security) {
  std::unique_ptr<Supervisor> supervisor(new Supervisor());
  supervisor->graph_name_ = graph.name;
  supervisor->domain_id_ = domain_id;
  supervisor->discovery_ = graph.discovery;
  supervisor->security_ = security;
  // In the order the host schedules them (runtime/host.h): the graph's, then its own.
  for (const graph::ResolvedComponent& component : resolved.components) {
    supervisor->scheduled_.push_back("component \"" + component.spec->name + "\" (" +
                                     component.schema->type_name + ")");
  }
  supervisor->scheduled_.push_back("the host's diagnostics publisher");
  supervisor->scheduled_.push_back("the host's clock publisher");
  for (const graph::ResolvedTopic& topic : resolved.topics) {
    if (!topic.exported || !topic.writer) continue;
    const graph::ResolvedComponent* writer = nullptr;
    for (const graph::ResolvedComponent& component : resolved.components) {
      if (component.spec->name == topic.writer->component) writer = &component;
    }
    const PortSchema* port = writer->schema->FindPort(topic.writer->port);
    if (port == nullptr || !port->has_safe_value) continue;
    auto instance = catalog.Create(writer->schema->type_name, writer->spec->name);
    if (!instance.ok()) return instance.status();
    const auto* output =
        static_cast<const OutputBase*>((*instance)->component().FindPort(topic.writer->port));
    supervisor->topics_.push_back({.name = topic.name,
                                   .type = topic.type,
                                   .qos = topic.qos,
                                   .safe_value = internal::PortAccess::SafeValue(*output)});
    supervisor->instances_.push_back(std::move(*instance));
  }
  void* page = mmap(nullptr, sizeof(SupervisedPage), PROT_READ | PROT_WRITE,
                    MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (page == MAP_FAILED) {
    return Status::Internal(std::string("cannot map the supervisor's shared page: ") +
                            std::strerror(errno));
  }
  supervisor->page_ = new (page) SupervisedPage();
  void* log_queue = mmap(nullptr, internal::LogService::SharedQueueBytes(), PROT_READ | PROT_WRITE,
                         MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (log_queue == MAP_FAILED) {
    return Status::Internal(std::string("cannot map the shared log queue: ") +
                            std::strerror(errno));
  }
  supervisor->log_queue_ = log_queue;
  return supervisor;
}

Supervisor::~Supervisor() {
  if (page_ != nullptr) {
    page_->~SupervisedPage();
    munmap(page_, sizeof(SupervisedPage));
  }
  // The log queue stays mapped: this process' own logging may still use it.
}

int Supervisor::ForkAndSupervise() {
  supervisor_pid_ = getpid();
  // The host's log lines pass through memory the supervisor can read after a crash.
  internal::LogService::UseSharedQueue(log_queue_);
  std::fflush(nullptr);  // nothing buffered is written twice
  const pid_t host = fork();
  if (host < 0) {
    std::fprintf(stderr, "plexus: cannot start the host process (fork: %s)\n",
                 std::strerror(errno));
    return 1;
  }
  if (host == 0) {
    // The host: its own process group, so that a terminal's Ctrl-C comes once, through the
    // supervisor; and it stops if the supervisor goes. That signal is not SIGTERM: Linux sends
    // it again as each of the dying supervisor's threads exits, and a second SIGTERM means
    // "exit at once". Ignored until the host's handler is in place, which then looks whether
    // the supervisor is already gone (SupervisorGone()).
    setpgid(0, 0);
    signal(kSupervisorGoneSignal, SIG_IGN);
    prctl(PR_SET_PDEATHSIG, kSupervisorGoneSignal);
    return -1;
  }
  return Supervise(host);
}

int Supervisor::Supervise(pid_t host) {
  supervised_host.store(host);
  struct sigaction action {};
  action.sa_handler = ForwardSignal;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);

  // After the fork: Fast DDS' threads must not exist in the host's copy of this process.
  auto standby =
      internal::StandbyWriters::Create(domain_id_, graph_name_, discovery_, security_, topics_);
  if (!standby.ok()) {
    std::fprintf(stderr, "plexus: warning: %s; the host runs without a supervisor\n",
                 standby.message().c_str());
  }
  int status = 0;
  while (waitpid(host, &status, 0) < 0 && errno == EINTR) {
  }
  const auto died = std::chrono::steady_clock::now();
  supervised_host.store(0);
  const int code = WIFEXITED(status)     ? WEXITSTATUS(status)
                   : WIFSIGNALED(status) ? 128 + WTERMSIG(status)
                                         : 1;
  if (page_->phase.load() == static_cast<int>(HostPhase::kShutDown)) return code;
  // Its last words first: what it logged but had not written out when it died.
  internal::LogService::DrainSharedQueue(log_queue_);
  if (!standby.ok()) {
    std::fprintf(stderr, "plexus: %s; there was no supervisor to publish its safe values\n",
                 DescribeDeath(host, status).c_str());
    return code;
  }
  const internal::StandbyOutcome outcome = (*standby)->Publish(kRepeatSafeValues);
  std::string published;
  for (const internal::StandbyReport& report : outcome.topics) {
    published += (published.empty() ? "" : ", ") + report.topic + " (" +
                 std::to_string(report.readers) + " reader" + (report.readers == 1 ? "" : "s") +
                 (report.acknowledged ? ", acknowledged" : "") + ")";
  }
  const double reaction_ms =
      std::chrono::duration<double, std::milli>(outcome.first_written - died).count();
  std::fprintf(stderr,
               "plexus: %s; the supervisor published the declared safe values on DDS, first "
               "%.1f ms after it saw the host die: %s\n",
               DescribeDeath(host, status).c_str(), reaction_ms, published.c_str());
  return code;
}

std::string Supervisor::DescribeDeath(pid_t host, int status) const {
  std::string text =
      "the host process " + std::to_string(host) + " of graph \"" + graph_name_ + "\" ";
  if (WIFSIGNALED(status)) {
    text += "died of signal " + std::to_string(WTERMSIG(status)) + " (" +
            strsignal(WTERMSIG(status)) + ")";
  } else {
    text += "ended with exit code " + std::to_string(WEXITSTATUS(status)) +
            " before its shutdown had written its safe values";
  }
  const std::uint64_t stepping = page_->record.stepping.load();
  const long index = internal::StepRecord::Component(stepping);
  const TimeNs into_run = page_->record.graph_time_ns.load() - page_->record.run_start_ns.load();
  if (index >= 0) {
    char when[48];
    std::snprintf(when, sizeof when, " %.3f s into the run", NsToSeconds(into_run));
    const auto component = static_cast<std::size_t>(index);
    text += " while " +
            (component < scheduled_.size() ? scheduled_[component] : "an unknown component") +
            " was in Step()" + when;
  } else {
    text += std::string(" ") + PhaseName(page_->phase.load()) + ", while no component was stepping";
  }
  return text;
}

}  // namespace plexus::cli
