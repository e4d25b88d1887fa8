#include "runtime/host.h"

#include <unistd.h>

#include <filesystem>
#include <map>

#include "component_access.h"
#include "log_service.h"
#include "runtime/diagnostics_publisher.h"

namespace plexus::internal {

namespace {
std::string HostName() {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}
}  // namespace

std::unique_ptr<Host> Host::Create(const graph::GraphSpec& graph,
                                   const graph::ResolvedGraph& resolved,
                                   const PluginCatalog& catalog, const RunOptions& options,
                                   Status& status) {
  return Create(
      graph, resolved,
      [&catalog](const std::string& type_name, const std::string& name) {
        return catalog.Create(type_name, name);
      },
      options, status);
}

std::unique_ptr<Host> Host::Create(const graph::GraphSpec& graph,
                                   const graph::ResolvedGraph& resolved,
                                   const InstanceFactory& make_instance, const RunOptions& options,
                                   Status& status) {
  std::unique_ptr<Host> host(new Host());
  host->options_ = options;
  host->graph_directory_ = std::filesystem::path(graph.file).parent_path().string();

  for (const graph::ResolvedComponent& component : resolved.components) {
    auto instance = make_instance(component.schema->type_name, component.spec->name);
    const auto& schemas = component.schema->parameters;
    for (std::size_t i = 0; i < schemas.size(); ++i) {
      status = instance->SetParameter(schemas[i].name, component.parameter_values[i]);
      if (!status.ok()) return nullptr;
    }
    host->instances_.push_back(std::move(instance));
  }
  std::vector<const ComponentInstance*> watched;
  for (const auto& instance : host->instances_) watched.push_back(instance.get());
  auto diagnostics = std::make_unique<ComponentInstance>(
      nullptr, std::make_unique<DiagnosticsPublisher>(watched, HostName()), "plexus_host",
      "plexus/Diagnostics");
  ComponentInstance* diagnostics_instance = diagnostics.get();
  host->instances_.push_back(std::move(diagnostics));

  if (options.dds) {
    host->bridge_ = DdsBridge::Create(
        DdsBridgeOptions{.domain_id = options.domain_id, .graph_name = graph.name,
                         .statistics = options.statistics},
        status);
    if (!status.ok()) return nullptr;
    DdsBridge* bridge = host->bridge_.get();
    LogService::SetSink([bridge](const LogLine& line) { bridge->PublishLog(line); });
  }

  // Topics, and the ports bound to them.
  std::map<std::string, TopicBuffer*> topics_by_name;
  auto make_topic = [&](const std::string& name, const TypeSupport& type,
                        const graph::QosSpec& qos) {
    host->topics_.push_back(std::make_unique<TopicBuffer>(
        name, type, static_cast<std::size_t>(qos.depth), &host->now_ns_));
    topics_by_name[name] = host->topics_.back().get();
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
      status = connect(*topic.writer);
      if (!status.ok()) return nullptr;
    }
    for (const graph::Endpoint& reader : topic.readers) {
      status = connect(reader);
      if (!status.ok()) return nullptr;
    }
    if (host->bridge_ && topic.exported) {
      status = topic.writer ? host->bridge_->AddWriter(*buffer, topic.qos)
                            : host->bridge_->AddReader(*buffer, topic.qos);
      if (!status.ok()) return nullptr;
    }
  }
  const graph::QosSpec diagnostics_qos{
      .reliability = graph::Reliability::kReliable,
      .depth = static_cast<int>(std::max<std::size_t>(1, watched.size()))};
  TopicBuffer* diagnostics_topic = make_topic(
      kDiagnosticsTopic, TypeSupportFor<plexus::msg::ComponentDiagnostics>(), diagnostics_qos);
  status = diagnostics_instance->Connect("diagnostics", diagnostics_topic);
  if (!status.ok()) return nullptr;
  if (host->bridge_) {
    status = host->bridge_->AddWriter(*diagnostics_topic, diagnostics_qos);
    if (!status.ok()) return nullptr;
  }

  // The schedule: graph order, then the diagnostics publisher (it reports on this tick's steps).
  std::vector<ScheduledComponent> schedule;
  for (std::size_t i = 0; i < host->instances_.size(); ++i) {
    ComponentInstance& instance = *host->instances_[i];
    ScheduledComponent scheduled{.instance = &instance};
    const Trigger& trigger = instance.component().trigger();
    if (trigger.kind == Trigger::Kind::kInput) {
      scheduled.trigger = static_cast<InputBase*>(instance.component().FindPort(trigger.input));
    } else {
      const double rate = i < resolved.components.size() ? resolved.components[i].rate_hz
                                                         : trigger.rate_hz;
      scheduled.period_ns = SecondsToNs(1.0 / rate);
      scheduled.rate_hz = rate;
    }
    for (const auto& port : instance.component().ports()) {
      TopicBuffer* topic = PortAccess::Topic(*port);
      if (port->schema().direction == PortDirection::kOutput && topic != nullptr &&
          host->bridge_) {
        scheduled.exported_outputs.push_back(topic);
      }
    }
    schedule.push_back(std::move(scheduled));
  }
  host->executor_ = std::make_unique<Executor>(
      std::move(schedule),
      ExecutorOptions{.mode = options.mode, .duration_ns = options.duration_ns,
                      .priority = graph.executor.priority, .cpus = graph.executor.cpus},
      host->bridge_.get(), &host->now_ns_);
  status = Status::Ok();
  return host;
}

Host::~Host() {
  Shutdown();
  if (bridge_) {
    LogService::Flush();  // lines logged during shutdown still reach the log topic
    LogService::SetSink(nullptr);
  }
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
  return Status::Ok();
}

ExecutorReport Host::Run() { return executor_->Run(); }

void Host::Stop() { executor_->RequestStop(); }

void Host::Shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  for (std::size_t i = started_; i-- > 0;) instances_[i]->Deactivate();
  // Safe values written by Deactivate() go out over DDS before the participant goes away.
  if (bridge_) {
    for (const auto& topic : topics_) bridge_->Export(*topic);
    // Losses in the bridge's queues are never silent.
    const std::uint64_t received = bridge_->dropped_received();
    const std::uint64_t sent = bridge_->dropped_sent();
    if (received + sent > 0) {
      Logger("dds").Warn("%llu received samples dropped (the executor fell behind), %llu samples "
                         "not published (the publisher thread fell behind)",
                         static_cast<unsigned long long>(received),
                         static_cast<unsigned long long>(sent));
    }
  }
  for (std::size_t i = started_; i-- > 0;) instances_[i]->Cleanup();
}

}  // namespace plexus::internal
