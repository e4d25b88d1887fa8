#include "runtime/standby_writers.h"

#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <set>
#include <thread>

#include "runtime/dds_settings.h"
#include "util/dds_identity.h"

namespace plexus::internal {

namespace dds = eprosima::fastdds::dds;

struct StandbyWriters::Impl {
  struct Writer {
    StandbyTopic topic;
    dds::DataWriter* writer = nullptr;
  };
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  std::vector<Writer> writers;

  ~Impl() {
    if (participant == nullptr) return;
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

StandbyWriters::StandbyWriters(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StandbyWriters::~StandbyWriters() = default;

Result<std::unique_ptr<StandbyWriters>> StandbyWriters::Create(int domain_id,
                                                               const std::string& graph_name,
                                                               const DiscoverySpec& discovery,
                                                               const SecuritySpec& security,
                                                               std::vector<StandbyTopic> topics) {
  auto impl = std::make_unique<Impl>();
  impl->participant = dds::DomainParticipantFactory::get_instance()->create_participant(
      domain_id, ParticipantQos(graph_name, kRoleSupervisor, discovery, security));
  if (impl->participant == nullptr) {
    return Status::Unavailable("the supervisor could not create a DDS participant on domain " +
                               std::to_string(domain_id));
  }
  // Writers made disabled: they join the domain only when the host has died.
  dds::PublisherQos publisher_qos = dds::PUBLISHER_QOS_DEFAULT;
  publisher_qos.entity_factory().autoenable_created_entities = false;
  impl->publisher = impl->participant->create_publisher(publisher_qos);
  if (impl->publisher == nullptr) {
    return Status::Unavailable("the supervisor could not create a DDS publisher");
  }
  std::set<std::string> registered;
  for (StandbyTopic& topic : topics) {
    const std::string type_name(topic.type->name);
    if (registered.insert(type_name).second) {
      dds::TypeSupport support(MakeTopicDataType(*topic.type).release());
      if (support.register_type(impl->participant) != ReturnCode_t::RETCODE_OK) {
        return Status::Unavailable("the supervisor could not register type " + type_name);
      }
    }
    dds::Topic* dds_topic =
        impl->participant->create_topic(topic.name, type_name, dds::TOPIC_QOS_DEFAULT);
    if (dds_topic == nullptr) {
      return Status::Unavailable("the supervisor could not create topic \"" + topic.name + "\"");
    }
    dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
    ApplyTopicQos(topic.qos, qos);
    dds::DataWriter* writer = impl->publisher->create_datawriter(dds_topic, qos);
    if (writer == nullptr) {
      return Status::Unavailable("the supervisor could not create a writer for \"" + topic.name +
                                 "\"");
    }
    impl->writers.push_back({std::move(topic), writer});
  }
  return std::unique_ptr<StandbyWriters>(new StandbyWriters(std::move(impl)));
}

StandbyOutcome StandbyWriters::Publish(TimeNs repeat_ns) {
  using Clock = std::chrono::steady_clock;
  for (Impl::Writer& writer : impl_->writers) writer.writer->enable();
  StandbyOutcome outcome;
  const Clock::time_point repeat_until = Clock::now() + std::chrono::nanoseconds(repeat_ns);
  bool first = true;
  do {
    for (Impl::Writer& writer : impl_->writers) {
      writer.writer->write(const_cast<void*>(writer.topic.safe_value));
    }
    if (first) outcome.first_written = Clock::now();
    first = false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (Clock::now() < repeat_until);
  const Clock::time_point ack_deadline = Clock::now() + std::chrono::seconds(1);
  std::vector<StandbyReport>& reports = outcome.topics;
  for (Impl::Writer& writer : impl_->writers) {
    StandbyReport report{.topic = writer.topic.name};
    dds::PublicationMatchedStatus matched;
    writer.writer->get_publication_matched_status(matched);
    report.readers = matched.current_count;
    if (writer.topic.qos.reliability == graph::Reliability::kReliable && report.readers > 0) {
      const auto left =
          std::chrono::duration_cast<std::chrono::nanoseconds>(ack_deadline - Clock::now());
      report.acknowledged =
          writer.writer->wait_for_acknowledgments(DurationOf(std::max<TimeNs>(0, left.count()))) ==
          ReturnCode_t::RETCODE_OK;
    }
    reports.push_back(std::move(report));
  }
  return outcome;
}

}  // namespace plexus::internal
