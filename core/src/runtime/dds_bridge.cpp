#include "runtime/dds_bridge.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/md5.h>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_map>
#include <vector>

#include "plexus/msg/diagnostics.h"

namespace plexus::internal {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// True on a Fast DDS thread while it runs ticks for the executor: writes go out directly (this
// thread may allocate; it is not the executor's) instead of through the publisher thread.
thread_local bool publishing_inline = false;

// A TopicDataType for any Plexus message type, driven by its TypeSupport. It mirrors what
// fastddsgen's *PubSubType does, once for all types, so that plugins never include Fast DDS.
class ErasedTopicDataType final : public dds::TopicDataType {
 public:
  explicit ErasedTopicDataType(const TypeSupport& type) : type_(type) {
    setName(std::string(type.name).c_str());
    std::size_t size = type.max_serialized_size;
    size += eprosima::fastcdr::Cdr::alignment(size, 4);  // possible submessage alignment
    m_typeSize = static_cast<uint32_t>(size) + 4;         // encapsulation
    m_isGetKeyDefined = type.has_key;
    key_buffer_.assign(std::max<std::size_t>(type.key_max_serialized_size, 16), 0);
    auto_fill_type_object(false);
    auto_fill_type_information(false);
  }

  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data),
                                         payload->max_size);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    payload->encapsulation =
        cdr.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
    cdr.serialize_encapsulation();
    if (!type_.serialize(data, cdr)) return false;
    payload->length = static_cast<uint32_t>(cdr.getSerializedDataLength());
    return true;
  }

  bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->length);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    try {
      cdr.read_encapsulation();
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
    payload->encapsulation =
        cdr.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
    return type_.deserialize(data, cdr);
  }

  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [this, data]() {
      return static_cast<uint32_t>(type_.serialized_size(data)) + 4u;
    };
  }

  void* createData() override {
    void* memory = ::operator new(type_.size, std::align_val_t(type_.alignment));
    type_.construct(memory);
    return memory;
  }

  void deleteData(void* data) override {
    type_.destroy(data);
    ::operator delete(data, std::align_val_t(type_.alignment));
  }

  bool getKey(void* data, rtps::InstanceHandle_t* handle, bool force_md5) override {
    if (!m_isGetKeyDefined) return false;
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(key_buffer_.data()),
                                         type_.key_max_serialized_size);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::BIG_ENDIANNESS);
    type_.serialize_key(data, cdr);
    if (force_md5 || type_.key_max_serialized_size > 16) {
      md5_.init();
      md5_.update(key_buffer_.data(), static_cast<unsigned int>(cdr.getSerializedDataLength()));
      md5_.finalize();
      for (uint8_t i = 0; i < 16; ++i) handle->value[i] = md5_.digest[i];
    } else {
      for (uint8_t i = 0; i < 16; ++i) handle->value[i] = key_buffer_[i];
    }
    return true;
  }

  // Never plain: a plain type lets Fast DDS 2.9 switch on data sharing by itself (hazard 1).
  bool is_plain() const override { return false; }
  bool is_bounded() const override { return false; }

 private:
  const TypeSupport& type_;
  std::vector<unsigned char> key_buffer_;
  MD5 md5_;
};

dds::ReliabilityQosPolicyKind ReliabilityOf(const graph::QosSpec& qos) {
  return qos.reliability == graph::Reliability::kReliable ? dds::RELIABLE_RELIABILITY_QOS
                                                          : dds::BEST_EFFORT_RELIABILITY_QOS;
}

eprosima::fastrtps::Duration_t DurationOf(TimeNs ns) {
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / kNsPerSecond),
                         static_cast<uint32_t>(ns % kNsPerSecond));
}

// The graph's QoS for one topic, the same on writers and readers so that they always match;
// plus what every Plexus endpoint gets (data sharing off: hazard 1).
template <typename EndpointQos>
void ApplyTopicQos(const graph::QosSpec& spec, EndpointQos& qos) {
  qos.reliability().kind = ReliabilityOf(spec);
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = spec.depth;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  if (spec.deadline_ns > 0) qos.deadline().period = DurationOf(spec.deadline_ns);
  qos.data_sharing().off();
  qos.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

// Samples on their way between the executor thread and a Fast DDS thread, in either direction:
// received (listener -> executor) or to publish (executor -> publisher thread). One producer and
// one consumer, each touching only its own counter and the slots the other released; the
// listener takes producer_mutex() because Fast DDS may call it from more than one thread. The
// executor's side never locks or allocates.
class SampleQueue {
 public:
  SampleQueue(const TypeSupport& type, std::size_t capacity) : type_(type), slots_(capacity) {
    for (auto& slot : slots_) {
      slot = ::operator new(type.size, std::align_val_t(type.alignment));
      type.construct(slot);
    }
    scratch_ = ::operator new(type.size, std::align_val_t(type.alignment));
    type.construct(scratch_);
  }
  ~SampleQueue() {
    for (void* slot : slots_) Free(slot);
    Free(scratch_);
  }

  // Producer: where to put the next sample (scratch when full: Commit() then counts it lost).
  void* ProducerSlot() {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= slots_.size()) return scratch_;
    return slots_[tail % slots_.size()];
  }
  void Commit(void* slot) {
    if (slot == scratch_) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }

  // Consumer: hands the oldest queued sample to `sink`; returns whether more wait.
  template <typename Sink>
  bool PopOne(Sink&& sink) {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    if (head == tail) return false;
    sink(slots_[head % slots_.size()]);
    head_.store(head + 1, std::memory_order_release);
    return tail - head > 1;
  }

  std::mutex& producer_mutex() { return producer_mutex_; }
  // Nothing queued, and nothing being consumed (a slot is released only after its sink ran).
  bool empty() const {
    return head_.load(std::memory_order_acquire) == tail_.load(std::memory_order_acquire);
  }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  void Free(void* sample) {
    type_.destroy(sample);
    ::operator delete(sample, std::align_val_t(type_.alignment));
  }

  const TypeSupport& type_;
  std::vector<void*> slots_;
  void* scratch_ = nullptr;
  std::mutex producer_mutex_;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace

struct DdsBridge::Impl {
  struct WriterChannel {
    dds::DataWriter* writer = nullptr;
    bool reliable = false;
    std::uint64_t published = 0;  // sequence number of the last sample queued for DDS
    std::unique_ptr<SampleQueue> queue;  // executor -> publisher thread
  };
  // Its own listener, so that a callback never looks anything up in a container that a later
  // AddReader() may be changing.
  struct ReaderChannel final : public dds::DataReaderListener {
    Impl* impl = nullptr;
    TopicBuffer* topic = nullptr;
    std::unique_ptr<SampleQueue> queue;  // listener -> executor
    dds::DataReader* reader = nullptr;
    void on_data_available(dds::DataReader* data_reader) override {
      impl->OnDataAvailable(*this, data_reader);
    }
  };

  int domain_id = 0;
  std::string graph_name;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::set<std::string> registered_types;
  std::map<std::string, dds::Topic*> topics;
  std::unordered_map<TopicBuffer*, WriterChannel> writers;
  // DataWriter::write() allocates (about five times per sample in Fast DDS 2.9, measured by
  // tests/core/runtime/host_test.cpp), so it runs on this thread, never on the executor's.
  std::thread publisher_thread;
  int publisher_fd = -1;
  std::atomic<bool> publisher_signalled{false};
  std::atomic<bool> stopping{false};
  std::vector<std::unique_ptr<ReaderChannel>> readers;
  dds::DataWriter* log_writer = nullptr;
  std::mutex log_mutex;
  plexus::msg::LogEntry log_entry;
  int wake_fd = -1;
  std::atomic<Executor*> executor{nullptr};

  ~Impl() {
    StopPublisher();
    for (auto& [topic, channel] : writers) {
      // Let reliable readers get the last samples (the safe values) before the writer goes.
      if (channel.reliable) channel.writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
    }
    if (participant != nullptr) {
      participant->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    }
    if (wake_fd >= 0) close(wake_fd);
    if (publisher_fd >= 0) close(publisher_fd);
  }

  void PublishQueued() {
    for (auto& [topic, channel] : writers) {
      while (channel.queue->PopOne([&](void* sample) { channel.writer->write(sample); })) {
      }
    }
  }

  void PublisherLoop() {
    while (!stopping.load(std::memory_order_acquire)) {
      std::uint64_t count = 0;
      [[maybe_unused]] const ssize_t got = read(publisher_fd, &count, sizeof count);  // blocks
      // A full barrier (read-modify-write, seq_cst) between clearing the flag and reading the
      // queues: with a plain store, a sample queued meanwhile could be missed without a wake-up.
      publisher_signalled.exchange(false, std::memory_order_seq_cst);
      PublishQueued();
    }
    PublishQueued();
  }

  void StartPublisher() {
    publisher_fd = eventfd(0, EFD_CLOEXEC);
    publisher_thread = std::thread([this] { PublisherLoop(); });
  }

  void StopPublisher() {
    if (!publisher_thread.joinable()) return;
    stopping.store(true, std::memory_order_release);
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t written = write(publisher_fd, &one, sizeof one);
    publisher_thread.join();
  }

  Status RegisterType(const TypeSupport& type) {
    const std::string name(type.name);
    if (registered_types.count(name) != 0) return Status::Ok();
    // The participant keeps the TypeSupport, and so the TopicDataType, for its lifetime.
    dds::TypeSupport support(new ErasedTopicDataType(type));
    if (support.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      return Status::Error("Fast DDS refused to register type " + name);
    }
    registered_types.insert(name);
    return Status::Ok();
  }

  Status TopicFor(const std::string& name, const TypeSupport& type, dds::Topic*& topic) {
    Status registered = RegisterType(type);
    if (!registered.ok()) return registered;
    auto it = topics.find(name);
    if (it != topics.end()) {
      topic = it->second;
      return Status::Ok();
    }
    topic = participant->create_topic(name, std::string(type.name), dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) {
      return Status::Error("Fast DDS could not create topic \"" + name + "\" of type " +
                           std::string(type.name));
    }
    topics.emplace(name, topic);
    return Status::Ok();
  }

  void OnDataAvailable(ReaderChannel& channel, dds::DataReader* reader) {
    bool any = false;
    {
      std::lock_guard lock(channel.queue->producer_mutex());
      dds::SampleInfo info;
      for (;;) {
        void* slot = channel.queue->ProducerSlot();
        if (reader->take_next_sample(slot, &info) != ReturnCode_t::RETCODE_OK) break;
        if (!info.valid_data) continue;
        channel.queue->Commit(slot);
        any = true;
      }
    }
    if (!any) return;
    bool ran = false;
    if (Executor* target = executor.load(std::memory_order_acquire)) {
      publishing_inline = true;
      ran = target->RunReceivedTicks();
      publishing_inline = false;
    }
    if (!ran) {
      const std::uint64_t one = 1;
      [[maybe_unused]] const ssize_t written = write(wake_fd, &one, sizeof one);
    }
  }
};

DdsBridge::DdsBridge(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsBridge::~DdsBridge() = default;

std::unique_ptr<DdsBridge> DdsBridge::Create(const DdsBridgeOptions& options, Status& status) {
  auto impl = std::make_unique<Impl>();
  impl->domain_id = options.domain_id;
  impl->graph_name = options.graph_name;
  impl->wake_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);

  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name("plexus/" + options.graph_name);
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const std::string identity = "plexus;graph=" + options.graph_name + ";host=" + host +
                               ";pid=" + std::to_string(getpid());
  qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(identity.begin(),
                                                                         identity.end()));
  if (options.statistics) {
    qos.properties().properties().emplace_back(
        "fastdds.statistics",
        "HISTORY_LATENCY_TOPIC;NETWORK_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;"
        "SUBSCRIPTION_THROUGHPUT_TOPIC;RTPS_SENT_TOPIC;RTPS_LOST_TOPIC;HEARTBEAT_COUNT_TOPIC;"
        "ACKNACK_COUNT_TOPIC;NACKFRAG_COUNT_TOPIC;GAP_COUNT_TOPIC;DATA_COUNT_TOPIC;"
        "RESENT_DATAS_TOPIC;SAMPLE_DATAS_TOPIC;PDP_PACKETS_TOPIC;EDP_PACKETS_TOPIC;"
        "DISCOVERY_TOPIC;PHYSICAL_DATA_TOPIC");
  }
  impl->participant =
      dds::DomainParticipantFactory::get_instance()->create_participant(options.domain_id, qos);
  if (impl->participant == nullptr) {
    status = Status::Error("Fast DDS could not create a participant on domain " +
                           std::to_string(options.domain_id) + " (see Fast DDS' error above)");
    return nullptr;
  }
  impl->publisher = impl->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  impl->subscriber = impl->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (impl->publisher == nullptr || impl->subscriber == nullptr) {
    status = Status::Error("Fast DDS could not create a publisher or subscriber");
    return nullptr;
  }

  // The log topic: keyed by nothing, best effort, a little history for late joiners.
  dds::Topic* log_topic = nullptr;
  status = impl->TopicFor("plexus/log", TypeSupportFor<plexus::msg::LogEntry>(), log_topic);
  if (!status.ok()) return nullptr;
  dds::DataWriterQos log_qos = dds::DATAWRITER_QOS_DEFAULT;
  log_qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  log_qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  log_qos.history().depth = 100;
  log_qos.data_sharing().off();
  impl->log_writer = impl->publisher->create_datawriter(log_topic, log_qos);
  impl->log_entry.host(host);
  status = Status::Ok();
  return std::unique_ptr<DdsBridge>(new DdsBridge(std::move(impl)));
}

Status DdsBridge::AddWriter(TopicBuffer& topic, const graph::QosSpec& spec) {
  dds::Topic* dds_topic = nullptr;
  Status status = impl_->TopicFor(topic.name(), topic.type(), dds_topic);
  if (!status.ok()) return status;
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  ApplyTopicQos(spec, qos);
  dds::DataWriter* writer = impl_->publisher->create_datawriter(dds_topic, qos);
  if (writer == nullptr) {
    return Status::Error("Fast DDS could not create a writer for topic \"" + topic.name() + "\"");
  }
  impl_->writers[&topic] = Impl::WriterChannel{
      writer, spec.reliability == graph::Reliability::kReliable, topic.written(),
      std::make_unique<SampleQueue>(
          topic.type(), std::max<std::size_t>(64, 2 * static_cast<std::size_t>(spec.depth)))};
  if (!impl_->publisher_thread.joinable()) impl_->StartPublisher();
  return Status::Ok();
}

Status DdsBridge::AddReader(TopicBuffer& topic, const graph::QosSpec& spec) {
  dds::Topic* dds_topic = nullptr;
  Status status = impl_->TopicFor(topic.name(), topic.type(), dds_topic);
  if (!status.ok()) return status;
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  ApplyTopicQos(spec, qos);
  auto channel = std::make_unique<Impl::ReaderChannel>();
  channel->impl = impl_.get();
  channel->topic = &topic;
  // Room for a burst of several ticks' worth of samples between two executor wake-ups.
  channel->queue = std::make_unique<SampleQueue>(
      topic.type(), std::max<std::size_t>(64, 2 * static_cast<std::size_t>(spec.depth)));
  Impl::ReaderChannel* raw_channel = channel.get();
  impl_->readers.push_back(std::move(channel));
  // The channel is complete before the reader exists: its listener may fire at once.
  dds::DataReader* reader = impl_->subscriber->create_datareader(
      dds_topic, qos, raw_channel, dds::StatusMask::data_available());
  if (reader == nullptr) {
    return Status::Error("Fast DDS could not create a reader for topic \"" + topic.name() + "\"");
  }
  raw_channel->reader = reader;
  return Status::Ok();
}

bool DdsBridge::Import() {
  bool more = false;
  for (auto& channel : impl_->readers) {
    TopicBuffer& topic = *channel->topic;
    more |= channel->queue->PopOne([&](const void* sample) { topic.WriteReceived(sample); });
  }
  return more;
}

void DdsBridge::Export(TopicBuffer& topic) {
  auto it = impl_->writers.find(&topic);
  if (it == impl_->writers.end()) return;
  Impl::WriterChannel& channel = it->second;
  if (channel.published == topic.written()) return;
  std::uint64_t next = std::max(channel.published + 1, topic.oldest());
  // Direct only when nothing older waits in the queue (it empties after each write), so samples
  // of one topic never overtake each other.
  if (publishing_inline && channel.queue->empty()) {
    for (; next <= topic.written(); ++next) {
      channel.writer->write(const_cast<void*>(topic.Sample(next)));
    }
    channel.published = topic.written();
    return;
  }
  for (; next <= topic.written(); ++next) {
    void* slot = channel.queue->ProducerSlot();
    topic.type().copy(slot, topic.Sample(next));
    channel.queue->Commit(slot);
  }
  channel.published = topic.written();
  // One wake-up per batch: a system call, but one that never blocks.
  if (!impl_->publisher_signalled.exchange(true, std::memory_order_seq_cst)) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t written = write(impl_->publisher_fd, &one, sizeof one);
  }
}

int DdsBridge::wake_fd() const { return impl_->wake_fd; }

void DdsBridge::AttachExecutor(Executor* executor) {
  impl_->executor.store(executor, std::memory_order_release);
}

void DdsBridge::PublishLog(const LogLine& line) {
  if (impl_->log_writer == nullptr) return;
  std::lock_guard lock(impl_->log_mutex);
  plexus::msg::LogEntry& entry = impl_->log_entry;
  entry.header().stamp_ns(static_cast<std::uint64_t>(line.wall_time_ns));
  entry.header().seq(entry.header().seq() + 1);
  entry.source(line.source);
  entry.severity(static_cast<plexus::msg::LogSeverity>(line.level));
  entry.text(line.text);
  impl_->log_writer->write(&entry);
}

std::uint64_t DdsBridge::dropped_received() const {
  std::uint64_t dropped = 0;
  for (const auto& channel : impl_->readers) dropped += channel->queue->dropped();
  return dropped;
}

std::uint64_t DdsBridge::dropped_sent() const {
  std::uint64_t dropped = 0;
  for (const auto& [topic, channel] : impl_->writers) dropped += channel.queue->dropped();
  return dropped;
}

}  // namespace plexus::internal
