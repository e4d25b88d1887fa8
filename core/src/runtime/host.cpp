#include "runtime/host.h"

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <filesystem>
#include <map>
#include <thread>

#include "component_access.h"
#include "log_service.h"
#include "runtime/diagnostics_publisher.h"

namespace plexus::internal {

namespace {

std::atomic<bool> any_host_abandoned{false};

std::string HostName() {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

// A component's watchdog time unless the graph sets one: ten budgets, and never less than a
// second (a loaded machine can stall a healthy step for a good fraction of that).
TimeNs DefaultWatchdog(TimeNs budget_ns) { return std::max(kNsPerSecond, 10 * budget_ns); }

// After a stop request, a step gets this long before the host gives up on it.
constexpr TimeNs kStopGrace = kNsPerSecond / 2;

}  // namespace

bool Host::AnyHostAbandoned() { return any_host_abandoned.load(); }

Result<std::unique_ptr<Host>> Host::Create(const graph::GraphSpec& graph,
                                           const graph::ResolvedGraph& resolved,
                                           const PluginCatalog& catalog,
                                           const RunOptions& options) {
  return Create(
      graph, resolved,
      [&catalog](const std::string& type_name, const std::string& name) {
        return catalog.Create(type_name, name);
      },
      options);
}

Result<std::unique_ptr<Host>> Host::Create(const graph::GraphSpec& graph,
                                           const graph::ResolvedGraph& resolved,
                                           const InstanceFactory& make_instance,
                                           const RunOptions& options) {
  std::unique_ptr<Host> host(new Host());
  host->options_ = options;
  host->graph_directory_ = std::filesystem::path(graph.file).parent_path().string();
  host->host_name_ = HostName();
  host->wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);

  std::vector<std::unique_ptr<ComponentInstance>> checkers;
  for (const graph::ResolvedComponent& component : resolved.components) {
    auto instance = make_instance(component.schema->type_name, component.spec->name);
    if (!instance.ok()) return instance.status();
    const auto& schemas = component.schema->parameters;
    for (std::size_t i = 0; i < schemas.size(); ++i) {
      Status status = (*instance)->SetParameter(schemas[i].name, component.parameter_values[i]);
      if (!status.ok()) return status;
    }
    host->instances_.push_back(std::move(*instance));
    // A spare instance checks changes at run time (parameter_service.h).
    std::unique_ptr<ComponentInstance>& checker = checkers.emplace_back();
    if (std::any_of(schemas.begin(), schemas.end(),
                    [](const ParameterSchema& schema) { return schema.runtime_changeable; })) {
      auto spare = make_instance(component.schema->type_name, component.spec->name);
      if (!spare.ok()) return spare.status();
      checker = std::move(*spare);
    }
  }
  std::vector<ComponentInstance*> graph_components;
  for (const auto& instance : host->instances_) graph_components.push_back(instance.get());
  host->parameters_ = std::make_unique<ParameterService>(graph_components, std::move(checkers));

  // Step budgets: the graph's, else the period; an input-triggered component gets the host's
  // shortest period, since a step that long makes the next tick late.
  TimeNs shortest_period = 0;
  for (const graph::ResolvedComponent& component : resolved.components) {
    if (component.rate_hz <= 0) continue;
    const TimeNs period = SecondsToNs(1.0 / component.rate_hz);
    if (shortest_period == 0 || period < shortest_period) shortest_period = period;
  }
  for (const graph::ResolvedComponent& component : resolved.components) {
    const TimeNs budget = component.spec->budget_ns.value_or(
        component.rate_hz > 0 ? SecondsToNs(1.0 / component.rate_hz) : shortest_period);
    host->budgets_ns_.push_back(budget);
    host->watchdogs_ns_.push_back(component.spec->watchdog_ns.value_or(DefaultWatchdog(budget)));
  }

  std::vector<const ComponentInstance*> watched;
  for (const auto& instance : host->instances_) watched.push_back(instance.get());
  auto add_host_component = [&](std::unique_ptr<Component> component, const char* name,
                                const char* type) {
    host->instances_.push_back(
        std::make_unique<ComponentInstance>(nullptr, std::move(component), name, type));
    // The host's own components have no budget; they still get the watchdog.
    host->budgets_ns_.push_back(0);
    host->watchdogs_ns_.push_back(DefaultWatchdog(0));
    return host->instances_.back().get();
  };
  ComponentInstance* diagnostics_instance = add_host_component(
      std::make_unique<DiagnosticsPublisher>(watched, host->budgets_ns_, host->host_name_),
      "plexus_host", "plexus/Diagnostics");

  if (options.dds) {
    auto bridge = DdsBridge::Create(DdsBridgeOptions{
        .domain_id = options.domain_id,
        .graph_name = graph.name,
        .discovery = graph.discovery,
        .security = options.security,
        .statistics = options.statistics,
        // Lockstep is not real time: it may wait for the publisher rather than drop samples.
        .wait_when_full = options.mode == ClockMode::kSimulated});
    if (!bridge.ok()) return bridge.status();
    host->bridge_ = std::move(*bridge);
    DdsBridge* raw_bridge = host->bridge_.get();
    LogService::SetSink([raw_bridge](const LogLine& line) { raw_bridge->PublishLog(line); });
  }

  // Topics, and the ports bound to them.
  auto make_topic = [&](const std::string& name, const TypeSupport& type,
                        const graph::QosSpec& qos) {
    host->topics_.push_back(std::make_unique<TopicBuffer>(
        name, type, static_cast<std::size_t>(qos.depth), host->now_ns_.get()));
    return host->topics_.back().get();
  };
  std::map<std::string, std::size_t> instance_index;
  for (std::size_t i = 0; i < resolved.components.size(); ++i) {
    instance_index[resolved.components[i].spec->name] = i;
  }
  for (const graph::ResolvedTopic& topic : resolved.topics) {
    TopicBuffer* buffer = make_topic(topic.name, *topic.type, topic.qos);
    auto connect = [&](const graph::Endpoint& endpoint) {
      return host->instances_[instance_index.at(endpoint.component)]->Connect(endpoint.port,
                                                                              buffer);
    };
    if (topic.writer) {
      if (Status status = connect(*topic.writer); !status.ok()) return status;
    }
    for (const graph::Endpoint& reader : topic.readers) {
      if (Status status = connect(reader); !status.ok()) return status;
    }
    if (host->bridge_ && topic.exported) {
      Status status = topic.writer ? host->bridge_->AddWriter(*buffer, topic.qos)
                                   : host->bridge_->AddReader(*buffer, topic.qos);
      if (!status.ok()) return status;
    }
  }
  const graph::QosSpec diagnostics_qos{
      .reliability = graph::Reliability::kReliable,
      .depth = static_cast<int>(std::max<std::size_t>(1, watched.size()))};
  host->diagnostics_topic_ = make_topic(
      kDiagnosticsTopic, TypeSupportFor<plexus::msg::ComponentDiagnostics>(), diagnostics_qos);
  if (Status status = diagnostics_instance->Connect("diagnostics", host->diagnostics_topic_);
      !status.ok()) {
    return status;
  }
  if (host->bridge_) {
    if (Status status = host->bridge_->AddWriter(*host->diagnostics_topic_, diagnostics_qos);
        !status.ok()) {
      return status;
    }
  }
  if (host->bridge_ && options.mode == ClockMode::kSimulated) {
    ComponentInstance* clock_instance = add_host_component(
        std::make_unique<ClockPublisher>(options.real_time_factor), "plexus_clock", "plexus/Clock");
    // Only the newest time matters: a tool that falls behind loses old clock samples, and the
    // lockstep run never waits for them.
    const graph::QosSpec clock_qos{.reliability = graph::Reliability::kBestEffort, .depth = 1};
    TopicBuffer* clock_topic =
        make_topic(kClockTopic, TypeSupportFor<plexus::msg::Clock>(), clock_qos);
    if (Status status = clock_instance->Connect("clock", clock_topic); !status.ok()) return status;
    if (Status status = host->bridge_->AddWriter(*clock_topic, clock_qos, {.droppable = true});
        !status.ok()) {
      return status;
    }
  }

  // The schedule: graph order, then the host's own components (diagnostics report on this
  // tick's steps).
  std::vector<ScheduledComponent> schedule;
  for (std::size_t i = 0; i < host->instances_.size(); ++i) {
    ComponentInstance& instance = *host->instances_[i];
    ScheduledComponent scheduled{.instance = &instance, .budget_ns = host->budgets_ns_[i]};
    const Trigger& trigger = instance.component().trigger();
    if (trigger.kind == Trigger::Kind::kInput) {
      scheduled.trigger = static_cast<InputBase*>(instance.component().FindPort(trigger.input));
    } else {
      const double rate =
          i < resolved.components.size() ? resolved.components[i].rate_hz : trigger.rate_hz;
      scheduled.period_ns = SecondsToNs(1.0 / rate);
      scheduled.rate_hz = rate;
    }
    for (const auto& port : instance.component().ports()) {
      TopicBuffer* topic = PortAccess::Topic(*port);
      if (port->schema().direction == PortDirection::kOutput && topic != nullptr && host->bridge_) {
        scheduled.exported_outputs.push_back(topic);
      }
    }
    schedule.push_back(std::move(scheduled));
  }
  host->executor_ = std::make_unique<Executor>(
      std::move(schedule),
      ExecutorOptions{.mode = options.mode,
                      .duration_ns = options.duration_ns,
                      .priority = graph.executor.priority,
                      .cpus = graph.executor.cpus,
                      .on_fault = graph.executor.on_fault == graph::FaultPolicySpec::kStop
                                      ? FaultPolicy::kStop
                                      : FaultPolicy::kContinue,
                      .real_time_factor = options.real_time_factor,
                      .step_record = options.step_record,
                      .prologue = host->parameters_.get()},
      host->bridge_.get(), host->now_ns_.get());
  return host;
}

Host::~Host() {
  Shutdown();
  // Before the bridge's participant goes. Not when abandoned: deleting a DDS entity waits for
  // Fast DDS' event thread, which waits for the reader whose listener thread the stuck step holds.
  if (abandoned_) {
    parameter_server_.release();
  } else {
    parameter_server_.reset();
  }
  if (bridge_) {
    LogService::Flush();  // lines logged during shutdown still reach the log topic
    LogService::SetSink(nullptr);
  }
  if (abandoned_) {
    // The stuck step's thread may still use these: they are never freed (see host.h).
    for (auto& instance : instances_) instance.release();
    for (auto& topic : topics_) topic.release();
    bridge_.release();
    parameters_.release();
    executor_.release();
    now_ns_.release();
    return;
  }
  if (wake_fd_ >= 0) close(wake_fd_);
}

TopicBuffer* Host::FindTopic(const std::string& name) const {
  for (const auto& topic : topics_) {
    if (topic->name() == name) return topic.get();
  }
  return nullptr;
}

Status Host::Start() {
  const ConfigureContext context{.simulated = options_.mode == ClockMode::kSimulated,
                                 .seed = options_.seed,
                                 .output_directory = options_.output_directory,
                                 .graph_directory = graph_directory_};
  for (; started_ < instances_.size(); ++started_) {
    Status status = instances_[started_]->Configure(context);
    if (!status.ok()) {
      ++started_;  // the failed one gets Cleanup() too, to release what it may hold
      Shutdown();
      return status;
    }
  }
  for (const auto& instance : instances_) {
    Status status = instance->Activate();
    if (!status.ok()) {
      Shutdown();
      return status;
    }
  }
  // Served once the components can take changes, so that tools find only running hosts.
  if (bridge_) {
    eprosima::fastdds::dds::DomainParticipant& participant = bridge_->participant();
    auto server = ParameterServer::Create(
        participant, *parameters_,
        DescribeHost(parameters_->components(), participant.get_qos().name().to_string(),
                     host_name_, getpid()));
    if (!server.ok()) {
      Shutdown();
      return server.status();
    }
    parameter_server_ = std::move(*server);
  }
  return Status::Ok();
}

void Host::Wake() const {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t written = write(wake_fd_, &one, sizeof one);
}

RunReport Host::Run() {
  // Shared with the executor thread, which outlives the host when its step never returns.
  struct Outcome {
    ExecutorReport report;
    std::atomic<bool> finished{false};
  };
  auto outcome = std::make_shared<Outcome>();
  StepRecord& record = executor_->step_record();
  auto watchdog = std::make_unique<StepWatchdog>(
      record, watchdogs_ns_,
      [this](std::size_t component, TimeNs elapsed) { OnHungStep(component, elapsed); });
  std::thread executor_thread([executor = executor_.get(), outcome, wake_fd = wake_fd_] {
    pthread_setname_np(pthread_self(), "plexus-executor");
    outcome->report = executor->Run();
    outcome->finished.store(true, std::memory_order_release);
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t written = write(wake_fd, &one, sizeof one);
  });
  bool grace_given = false;
  while (!outcome->finished.load(std::memory_order_acquire) &&
         hung_.load(std::memory_order_acquire) == nullptr) {
    if (stop_requested_.load() && !grace_given) {
      watchdog->Shorten(kStopGrace);
      grace_given = true;
    }
    pollfd wake{.fd = wake_fd_, .events = POLLIN, .revents = 0};
    poll(&wake, 1, -1);
    std::uint64_t count = 0;
    [[maybe_unused]] const ssize_t drained = read(wake_fd_, &count, sizeof count);
  }
  // A stuck step first: when it is stuck on a DDS thread, the executor's thread finishes too.
  if (hung_.load(std::memory_order_acquire) == nullptr) {
    executor_thread.join();
    watchdog.reset();
    return RunReport{.executor = outcome->report};
  }
  // The executor thread is stuck in a step: leave it there (host.h).
  executor_thread.detach();
  watchdog.reset();
  abandoned_ = true;
  any_host_abandoned.store(true);
  RunReport report;
  report.hung = hung_.load();
  report.executor.start_ns = record.run_start_ns.load(std::memory_order_relaxed);
  report.executor.end_ns = record.graph_time_ns.load(std::memory_order_relaxed);
  report.executor.faulted = true;
  report.executor.first_fault = report.hung;
  for (const auto& instance : instances_) {
    report.executor.steps += instance->statistics().step_count.load(std::memory_order_relaxed);
    report.executor.overruns += instance->statistics().overruns.load(std::memory_order_relaxed);
  }
  return report;
}

void Host::Stop() {
  stop_requested_.store(true);
  executor_->RequestStop();
  Wake();
}

void Host::PublishSafeValuesNow(const ComponentInstance& instance) {
  if (!bridge_) return;
  for (const auto& port : instance.component().ports()) {
    if (port->schema().direction != PortDirection::kOutput) continue;
    TopicBuffer* topic = PortAccess::Topic(*port);
    const void* safe = PortAccess::SafeValue(static_cast<const OutputBase&>(*port));
    if (topic != nullptr && safe != nullptr) bridge_->WriteNow(*topic, safe);
  }
}

void Host::OnHungStep(std::size_t component, TimeNs elapsed_ns) {
  ComponentInstance& instance = *instances_[component];
  char reason[sizeof FaultReport::reason];
  std::snprintf(reason, sizeof reason,
                "did not return within its watchdog time (%.3f s; it had run %.3f s), so the "
                "host gave up on it",
                NsToSeconds(watchdogs_ns_[component]), NsToSeconds(elapsed_ns));
  const StepRecord& record = executor_->step_record();
  instance.FaultFromWatchdog(record.graph_time_ns.load(std::memory_order_relaxed), reason);
  PublishSafeValuesNow(instance);
  if (bridge_ && diagnostics_topic_ != nullptr) {
    plexus::msg::ComponentDiagnostics sample = DiagnosticsSampleFor(instance, host_name_);
    FillDiagnostics(instance, budgets_ns_[component],
                    record.graph_time_ns.load(std::memory_order_relaxed), sample);
    bridge_->WriteNow(*diagnostics_topic_, &sample);
  }
  Logger("host").Error(
      "%s; safe values written to DDS: %s. Its thread is stuck in that step, so the host stops: "
      "the other components are deactivated (a second Ctrl-C ends the process at once)",
      instance.DescribeFault().c_str(),
      instance.safe_outputs().empty() ? "none (no output declares one)"
                                      : instance.safe_outputs().c_str());
  hung_.store(&instance, std::memory_order_release);
  executor_->AbandonStuckTick();
  Wake();
}

void Host::Shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  parameters_->Close();  // no tick applies changes any more
  for (std::size_t i = started_; i-- > 0;) instances_[i]->Deactivate();
  // Safe values written by Deactivate() go out over DDS before the participant goes away.
  if (bridge_) {
    const ComponentInstance* hung = hung_.load();
    for (const auto& topic : topics_) {
      // What a stuck step wrote after its last export must not follow its safe values.
      bool written_by_hung = false;
      if (hung != nullptr) {
        for (const auto& port : hung->component().ports()) {
          written_by_hung |= port->schema().direction == PortDirection::kOutput &&
                             PortAccess::Topic(*port) == topic.get();
        }
      }
      if (!written_by_hung) bridge_->Export(*topic);
    }
    if (hung != nullptr) PublishSafeValuesNow(*hung);
    // Losses in the bridge's queues are never silent.
    const std::uint64_t received = bridge_->dropped_received();
    const std::uint64_t sent = bridge_->dropped_sent();
    if (received + sent > 0) {
      Logger("dds").Warn(
          "%llu received samples dropped (the executor fell behind), %llu samples "
          "not published (the publisher thread fell behind)",
          static_cast<unsigned long long>(received), static_cast<unsigned long long>(sent));
    }
    for (const DdsBridge::TopicLoss& loss : bridge_->losses()) {
      Logger("dds").Warn(
          "topic \"%s\": %llu samples of its writer never arrived, in %llu gaps of its "
          "sequence numbers (lost on the network or while cut off); %llu came out of order",
          loss.topic.c_str(), static_cast<unsigned long long>(loss.samples),
          static_cast<unsigned long long>(loss.gaps),
          static_cast<unsigned long long>(loss.out_of_order));
    }
    // Reliable readers get the last samples (the safe values) before the process may end.
    bridge_->Flush();
  }
  for (std::size_t i = started_; i-- > 0;) instances_[i]->Cleanup();
}

}  // namespace plexus::internal
