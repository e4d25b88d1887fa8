#include "runtime/parameter_server.h"

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <deque>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <thread>

#include "component_access.h"
#include "graph/component_schema.h"
#include "runtime/dds_settings.h"

namespace plexus::internal {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

template <typename Qos>
Qos ServiceQos(Qos qos, bool durable, int depth) {
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind =
      durable ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.data_sharing().off();
  // Payloads of their real size (the types' bound is megabytes of unbounded strings), kept in the
  // pool once released. DYNAMIC_RESERVE frees them instead, and the last release of a received
  // sample can be the receive thread's, after a take on another thread: ordered only by the
  // payload's reference count, an atomic inside uninstrumented Fast DDS, so ThreadSanitizer
  // reported the free as racing with the take's deserialization.
  qos.endpoint().history_memory_policy = rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return qos;
}

msg::ParameterInfo InfoOf(const ParameterService::Parameter& parameter) {
  const ParameterSchema& schema = *parameter.schema;
  msg::ParameterInfo info;
  info.component_name(parameter.component->name());
  info.component_type(parameter.component->type_name());
  info.component_state(LifecycleStateName(parameter.component->state()));
  info.name(schema.name);
  info.type(ParameterTypeName(schema.type));
  info.value(parameter.value);
  if (schema.default_value) info.default_value(FormatParameterValue(*schema.default_value));
  info.range(graph::DescribeParameterRange(schema));
  info.unit(schema.unit);
  info.doc(schema.doc);
  info.runtime_changeable(schema.runtime_changeable);
  info.changeable_now(parameter.changeable_now);
  return info;
}

}  // namespace

Result<dds::Topic*> ServiceTopic(dds::DomainParticipant& participant, const char* name,
                                 const TypeSupport& type) {
  const std::string type_name(type.name);
  if (participant.find_type(type_name).empty()) {
    dds::TypeSupport support(MakeTopicDataType(type).release());
    if (support.register_type(&participant) != ReturnCode_t::RETCODE_OK) {
      return Status::Unavailable("Fast DDS refused to register type " + type_name);
    }
  }
  dds::Topic* topic = participant.create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    return Status::Unavailable("Fast DDS could not create topic \"" + std::string(name) + "\"");
  }
  return topic;
}

dds::DataWriterQos ServiceWriterQos(bool durable, int depth) {
  return ServiceQos(dds::DATAWRITER_QOS_DEFAULT, durable, depth);
}

dds::DataReaderQos ServiceReaderQos(bool durable, int depth) {
  return ServiceQos(dds::DATAREADER_QOS_DEFAULT, durable, depth);
}

msg::HostDescription DescribeHost(const std::vector<ComponentInstance*>& components,
                                  const std::string& node, const std::string& host, long pid) {
  msg::HostDescription description;
  description.node(node);
  description.host(host);
  description.pid(pid);
  for (ComponentInstance* instance : components) {
    msg::ComponentInfo component;
    component.name(instance->name());
    component.type(instance->type_name());
    auto add = [&](const PortBase& port, bool output) {
      msg::PortInfo info;
      info.name(port.name());
      info.output(output);
      info.topic(port.topic_name());
      const TopicBuffer* topic = PortAccess::Topic(port);
      if (port.schema().type != nullptr) {
        info.type(std::string(port.schema().type->name));
      } else if (topic != nullptr) {
        info.type(std::string(topic->type().name));  // an input of any type: its topic's
      }
      component.ports().push_back(std::move(info));
    };
    // Inputs of any type bound to several topics appear once per topic ("in[0]", "in[1]").
    PortAccess::ForEachInput(instance->component(), [&](InputBase& input) { add(input, false); });
    for (const auto& port : instance->component().ports()) {
      if (port->schema().direction == PortDirection::kOutput) add(*port, true);
    }
    description.components().push_back(std::move(component));
  }
  return description;
}

struct ParameterServer::Impl final : public dds::DataReaderListener {
  dds::DomainParticipant* participant = nullptr;
  ParameterService* service = nullptr;
  msg::HostDescription description;  // node, host and pid are the replies' too
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::vector<dds::Topic*> topics;
  dds::DataReader* requests = nullptr;
  dds::DataWriter* replies = nullptr;
  dds::DataWriter* events = nullptr;
  dds::DataWriter* description_writer = nullptr;
  std::uint64_t event_seq = 0;
  // Requests taken by the listener, for the server's thread. The listener takes them itself, on
  // Fast DDS' receive thread: a take from a thread of ours raced (ThreadSanitizer) with that
  // thread releasing the sample's payload.
  std::mutex pending_mutex;
  std::deque<msg::ParameterRequest> pending;
  int wake_fd = -1;
  std::atomic<bool> stopping{false};
  std::thread thread;

  ~Impl() override {
    if (thread.joinable()) {
      stopping.store(true);
      Wake();
      thread.join();
    }
    if (publisher != nullptr) {
      for (dds::DataWriter* writer : {replies, events, description_writer}) {
        if (writer != nullptr) publisher->delete_datawriter(writer);
      }
      participant->delete_publisher(publisher);
    }
    if (subscriber != nullptr) {
      if (requests != nullptr) subscriber->delete_datareader(requests);
      participant->delete_subscriber(subscriber);
    }
    for (dds::Topic* topic : topics) participant->delete_topic(topic);
    if (wake_fd >= 0) close(wake_fd);
  }

  void Wake() {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t written = write(wake_fd, &one, sizeof one);
  }

  void on_data_available(dds::DataReader* reader) override {
    msg::ParameterRequest request;
    dds::SampleInfo info;
    bool taken = false;
    while (reader->take_next_sample(&request, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(pending_mutex);
      pending.push_back(std::move(request));
      taken = true;
    }
    if (taken) Wake();
  }

  template <typename Message>
  Result<dds::Topic*> TopicFor(const char* name) {
    PLEXUS_ASSIGN_OR_RETURN(dds::Topic * topic,
                            ServiceTopic(*participant, name, TypeSupportFor<Message>()));
    topics.push_back(topic);
    return topic;
  }

  template <typename Message>
  Result<dds::DataWriter*> WriterFor(const char* name, const dds::DataWriterQos& qos) {
    PLEXUS_ASSIGN_OR_RETURN(dds::Topic * topic, TopicFor<Message>(name));
    dds::DataWriter* writer = publisher->create_datawriter(topic, qos);
    if (writer == nullptr) {
      return Status::Unavailable("Fast DDS could not create a writer for \"" + std::string(name) +
                                 "\"");
    }
    return writer;
  }

  void Loop() {
    pthread_setname_np(pthread_self(), "plexus-params");
    std::deque<msg::ParameterRequest> taken;
    while (!stopping.load()) {
      {
        std::lock_guard lock(pending_mutex);
        taken.swap(pending);
      }
      for (const msg::ParameterRequest& request : taken) Answer(request);
      taken.clear();
      pollfd wake{.fd = wake_fd, .events = POLLIN, .revents = 0};
      poll(&wake, 1, -1);
      std::uint64_t count = 0;
      [[maybe_unused]] const ssize_t drained = read(wake_fd, &count, sizeof count);
    }
  }

  void Answer(const msg::ParameterRequest& request) {
    const bool to_all = request.node().size() == 0 && request.operation() == msg::PARAMETER_LIST;
    if (!to_all && request.node().to_string() != description.node().to_string()) return;
    msg::ParameterReply reply;
    reply.client(request.client());
    reply.request_id(request.request_id());
    reply.node(description.node());
    reply.host(description.host());
    reply.pid(description.pid());
    Status error = Status::Ok();
    switch (request.operation()) {
      case msg::PARAMETER_LIST: {
        auto listed = service->List(request.component_name().to_string());
        if (!listed.ok()) {
          error = listed.status();
          break;
        }
        for (const auto& parameter : *listed) reply.parameters().push_back(InfoOf(parameter));
        break;
      }
      case msg::PARAMETER_GET: {
        auto got =
            service->Get(request.component_name().to_string(), request.parameter().to_string());
        if (!got.ok()) {
          error = got.status();
          break;
        }
        reply.parameters().push_back(InfoOf(*got));
        break;
      }
      case msg::PARAMETER_SET: {
        error = service->Post(
            request.component_name().to_string(), request.parameter().to_string(),
            request.value().to_string(),
            request.apply_at_ns() < 0 ? ParameterService::kNextTick : request.apply_at_ns());
        auto changed = error.ok() ? service->Await() : Result<ParameterService::Change>(error);
        if (!changed.ok()) {
          error = changed.status();
          Logger("host").Warn("parameter change asked by %s refused: %s", request.client().c_str(),
                              error.message().c_str());
          break;
        }
        Announce(*changed, request.client().to_string());
        reply.applied_at_ns(changed->since_start_ns);
        reply.old_value(changed->old_value);
        reply.parameters().push_back(InfoOf(changed->parameter));
        break;
      }
    }
    reply.ok(error.ok());
    reply.error(error.message());
    replies->write(&reply);
  }

  // The change in the host's log and on the event topic, stamped with the tick's graph time.
  void Announce(const ParameterService::Change& change, const std::string& client) {
    const ParameterService::Parameter& parameter = change.parameter;
    Logger("host").Info(
        "%s parameter \"%s\" changed from %s to %s at %.3f s into the run (asked by %s)",
        parameter.component->Describe().c_str(), parameter.schema->name.c_str(),
        change.old_value.c_str(), parameter.value.c_str(), NsToSeconds(change.since_start_ns),
        client.c_str());
    msg::ParameterEvent event;
    event.header().stamp_ns(static_cast<std::uint64_t>(change.graph_time_ns));
    event.header().seq(++event_seq);
    event.node(description.node());
    event.component_name(parameter.component->name());
    event.parameter(parameter.schema->name);
    event.old_value(change.old_value);
    event.new_value(parameter.value);
    event.client(client);
    events->write(&event);
  }
};

ParameterServer::ParameterServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ParameterServer::~ParameterServer() = default;

Result<std::unique_ptr<ParameterServer>> ParameterServer::Create(
    dds::DomainParticipant& participant, ParameterService& service,
    const msg::HostDescription& description) {
  auto impl = std::make_unique<Impl>();
  impl->participant = &participant;
  impl->service = &service;
  impl->description = description;
  impl->wake_fd = eventfd(0, EFD_CLOEXEC);
  impl->publisher = participant.create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  impl->subscriber = participant.create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (impl->publisher == nullptr || impl->subscriber == nullptr) {
    return Status::Unavailable(
        "Fast DDS could not create the parameter service's publisher or subscriber");
  }
  PLEXUS_ASSIGN_OR_RETURN(
      impl->replies, impl->WriterFor<msg::ParameterReply>(
                         kParameterReplyTopic, ServiceWriterQos(/*durable=*/true, kReplyDepth)));
  PLEXUS_ASSIGN_OR_RETURN(
      impl->events, impl->WriterFor<msg::ParameterEvent>(
                        kParameterEventTopic, ServiceWriterQos(/*durable=*/false, kEventDepth)));
  PLEXUS_ASSIGN_OR_RETURN(impl->description_writer,
                          impl->WriterFor<msg::HostDescription>(
                              kHostDescriptionTopic, ServiceWriterQos(/*durable=*/true, 1)));
  PLEXUS_ASSIGN_OR_RETURN(dds::Topic * request_topic,
                          impl->TopicFor<msg::ParameterRequest>(kParameterRequestTopic));
  impl->requests = impl->subscriber->create_datareader(
      request_topic, ServiceReaderQos(/*durable=*/false, kReplyDepth), impl.get(),
      dds::StatusMask::data_available());
  if (impl->requests == nullptr) {
    return Status::Unavailable("Fast DDS could not create a reader for \"" +
                               std::string(kParameterRequestTopic) + "\"");
  }
  impl->description_writer->write(&impl->description);
  Impl* raw = impl.get();
  impl->thread = std::thread([raw] { raw->Loop(); });
  return std::unique_ptr<ParameterServer>(new ParameterServer(std::move(impl)));
}

}  // namespace plexus::internal
