#include "runtime/dds_bridge.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_map>
#include <vector>

#include "plexus/msg/diagnostics.h"
#include "runtime/dds_settings.h"
#include "util/dds_identity.h"

namespace plexus::internal {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// True on a Fast DDS thread while it runs ticks for the executor: writes go out directly (this
// thread may allocate; it is not the executor's) instead of through the publisher thread.
thread_local bool publishing_inline = false;

// Samples on their way between the executor thread and a Fast DDS thread, in either direction:
// received (listener -> executor) or to publish (executor -> publisher thread). One producer and
// one consumer, each touching only its own counter and the slots the other released (a reader
// channel makes sure only one listener thread produces at a time, ReaderChannel::draining). The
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

  // No free slot: the producer would get the scratch slot.
  bool full() const {
    return tail_.load(std::memory_order_relaxed) - head_.load(std::memory_order_acquire) >=
           slots_.size();
  }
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
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

// Who the other participants are, to name a lost writer: filled from discovery.
class PeerDirectory final : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    const std::vector<rtps::octet>& user_data = info.info.m_userData.data_vec();
    const std::string peer = DescribePeer(std::string(user_data.begin(), user_data.end()),
                                          info.info.m_participantName.to_string());
    const rtps::GuidPrefix_t prefix = info.info.m_guid.guidPrefix;
    if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      std::lock_guard lock(mutex_);
      peers_[prefix] = peer;
      return;
    }
    if (info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
      Logger("dds").Warn(
          "%s stopped answering: its participant lease expired, so all its "
          "writers and readers are gone",
          peer.c_str());
    }
    std::lock_guard lock(mutex_);
    peers_.erase(prefix);
  }

  // "plexus/plant (pid 12 on robot)", or "an unknown participant".
  std::string Describe(const rtps::InstanceHandle_t& endpoint) const {
    rtps::GUID_t guid;
    rtps::iHandle2GUID(guid, endpoint);
    std::lock_guard lock(mutex_);
    const auto found = peers_.find(guid.guidPrefix);
    return found == peers_.end() ? std::string("an unknown participant") : found->second;
  }

 private:
  mutable std::mutex mutex_;
  std::map<rtps::GuidPrefix_t, std::string> peers_;
};

const char* PolicyName(dds::QosPolicyId_t policy) {
  switch (policy) {
    case dds::RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case dds::DURABILITY_QOS_POLICY_ID:
      return "durability";
    case dds::DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case dds::LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case dds::OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case dds::PARTITION_QOS_POLICY_ID:
      return "partition";
    case dds::LATENCYBUDGET_QOS_POLICY_ID:
      return "latency budget";
    case dds::DESTINATIONORDER_QOS_POLICY_ID:
      return "destination order";
    case dds::PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case dds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "data representation";
    default:
      return "another policy";
  }
}

std::string FormatMs(TimeNs ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%g ms", static_cast<double>(ns) / 1e6);
  return text;
}

}  // namespace

struct DdsBridge::Impl {
  struct WriterChannel;
  // What a writer is told about its readers and its own deadline.
  struct WriterListener final : public dds::DataWriterListener {
    WriterChannel* channel = nullptr;
    void on_offered_deadline_missed(dds::DataWriter*,
                                    const dds::OfferedDeadlineMissedStatus&) override {
      if (!channel->deadline_missed.exchange(true)) {
        Logger("dds").Warn(
            "topic \"%s\": this host wrote nothing within the topic's %s deadline "
            "(is its writer faulted or held?)",
            channel->topic->name().c_str(), FormatMs(channel->deadline_ns).c_str());
      }
    }
    void on_offered_incompatible_qos(dds::DataWriter*,
                                     const dds::OfferedIncompatibleQosStatus& status) override {
      Logger("dds").Warn(
          "topic \"%s\": a reader requests a %s this writer does not offer, so "
          "they do not match (plexus topic info %s explains it)",
          channel->topic->name().c_str(), PolicyName(status.last_policy_id),
          channel->topic->name().c_str());
    }
    void on_publication_matched(dds::DataWriter*,
                                const dds::PublicationMatchedStatus& status) override {
      channel->matched_readers.store(status.current_count, std::memory_order_release);
      // The writer's half of a match, so that a system's start-up can be timed from both sides
      // (bench/netns_latency.sh).
      if (status.current_count_change > 0) {
        Logger("dds").Debug("topic \"%s\": matched a reader (%d in all)",
                            channel->topic->name().c_str(), status.current_count);
      }
    }
  };
  struct WriterChannel {
    TopicBuffer* topic = nullptr;
    dds::DataWriter* writer = nullptr;
    bool reliable = false;
    bool droppable = false;
    TimeNs deadline_ns = 0;
    std::uint64_t published = 0;         // sequence number of the last sample queued for DDS
    std::unique_ptr<SampleQueue> queue;  // executor -> publisher thread
    std::unique_ptr<WriterListener> listener;
    // The topic's deadline passed without a write; cleared (and said) by the next write.
    std::atomic<bool> deadline_missed{false};
    std::atomic<int> matched_readers{0};
    std::atomic<std::uint64_t> written{0};  // samples handed to DataWriter::write()
  };
  // Its own listener, so that a callback never looks anything up in a container that a later
  // AddReader() may be changing.
  struct ReaderChannel final : public dds::DataReaderListener {
    Impl* impl = nullptr;
    TopicBuffer* topic = nullptr;
    TimeNs deadline_ns = 0;
    TimeNs liveliness_ns = 0;
    std::unique_ptr<SampleQueue> queue;  // listener -> executor
    dds::DataReader* reader = nullptr;
    // One listener thread takes samples at a time; another that finds it busy leaves a note
    // (pending) for it instead of waiting (no lock is held while calling into Fast DDS).
    std::atomic<bool> draining{false};
    std::atomic<int> pending{0};
    // The writer was lost or missed the deadline, and no sample came since (Import() moves it
    // into the topic).
    std::atomic<bool> lost{false};
    std::atomic<bool> deadline_missed{false};
    std::atomic<int> matched{0};
    std::atomic<std::uint64_t> missed_deadlines{0};
    // Samples its writer wrote that never arrived, from the gaps in the writer's header sequence
    // numbers (types with a SampleHeader only). Only the thread that holds `draining` touches
    // last_seq.
    std::uint64_t last_seq = 0;
    std::atomic<bool> new_writer{true};  // the next sample starts the count afresh
    std::atomic<std::uint64_t> samples_lost{0};
    std::atomic<std::uint64_t> gaps{0};
    std::atomic<std::uint64_t> out_of_order{0};

    void on_data_available(dds::DataReader* data_reader) override {
      impl->OnDataAvailable(*this, data_reader);
    }
    void on_subscription_matched(dds::DataReader*,
                                 const dds::SubscriptionMatchedStatus& status) override {
      matched.store(status.current_count);
      const std::string peer = impl->peers.Describe(status.last_publication_handle);
      if (status.current_count_change > 0) {
        new_writer.store(true, std::memory_order_release);
        Logger("dds").Debug("topic \"%s\": matched a writer of %s", topic->name().c_str(),
                            peer.c_str());
        return;
      }
      if (status.current_count_change < 0 && status.current_count == 0) {
        lost.store(true, std::memory_order_release);
        Logger("dds").Warn(
            "topic \"%s\": its writer in %s went away (unmatched); its readers "
            "here are held until a sample comes",
            topic->name().c_str(), peer.c_str());
      }
    }
    void on_liveliness_changed(dds::DataReader*,
                               const dds::LivelinessChangedStatus& status) override {
      const std::string peer = impl->peers.Describe(status.last_publication_handle);
      Logger("dds").Debug("topic \"%s\": liveliness of %s: %d alive (%+d), %d not alive (%+d)",
                          topic->name().c_str(), peer.c_str(), status.alive_count,
                          status.alive_count_change, status.not_alive_count,
                          status.not_alive_count_change);
      if (status.alive_count_change < 0 && status.alive_count == 0) {
        lost.store(true, std::memory_order_release);
        Logger("dds").Warn(
            "topic \"%s\": its writer in %s lost its liveliness (no sign of life "
            "for the topic's %s lease); its readers here are held until a "
            "sample comes",
            topic->name().c_str(), peer.c_str(), FormatMs(liveliness_ns).c_str());
      } else if (status.alive_count_change > 0 && lost.load()) {
        Logger("dds").Info("topic \"%s\": its writer in %s is alive again", topic->name().c_str(),
                           peer.c_str());
      }
    }
    void on_requested_deadline_missed(dds::DataReader*,
                                      const dds::RequestedDeadlineMissedStatus& status) override {
      missed_deadlines.store(static_cast<std::uint64_t>(status.total_count));
      if (deadline_missed.exchange(true)) return;  // said once until samples come again
      lost.store(true, std::memory_order_release);
      Logger("dds").Warn(
          "topic \"%s\": no sample within its %s deadline; its readers here are "
          "held until a sample comes",
          topic->name().c_str(), FormatMs(deadline_ns).c_str());
    }
    void on_requested_incompatible_qos(dds::DataReader*,
                                       const dds::RequestedIncompatibleQosStatus& status) override {
      Logger("dds").Warn(
          "topic \"%s\": a writer offers a %s this reader cannot accept, so they "
          "do not match (plexus topic info %s explains it)",
          topic->name().c_str(), PolicyName(status.last_policy_id), topic->name().c_str());
    }
  };

  int domain_id = 0;
  std::string graph_name;
  bool wait_when_full = false;
  PeerDirectory peers;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::set<std::string> registered_types;
  std::map<std::string, dds::Topic*> topics;
  std::unordered_map<TopicBuffer*, std::unique_ptr<WriterChannel>> writers;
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
    Flush();
    if (participant != nullptr) DeleteEntities();
    if (wake_fd >= 0) close(wake_fd);
    if (publisher_fd >= 0) close(publisher_fd);
  }

  // Entity by entity, each with its own delete call (not DomainParticipant::
  // delete_contained_entities: there Fast DDS 2.9, with statistics on, wrote a change through a
  // writer whose RTPS endpoint it had already freed; TSan caught it).
  void DeleteEntities() {
    if (publisher != nullptr) {
      for (auto& [buffer, channel] : writers) publisher->delete_datawriter(channel->writer);
      if (log_writer != nullptr) publisher->delete_datawriter(log_writer);
      participant->delete_publisher(publisher);
    }
    if (subscriber != nullptr) {
      for (const auto& channel : readers) subscriber->delete_datareader(channel->reader);
      participant->delete_subscriber(subscriber);
    }
    for (const auto& [name, topic] : topics) participant->delete_topic(topic);
    if (dds::DomainParticipantFactory::get_instance()->delete_participant(participant) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      Logger("dds").Warn(
          "Fast DDS did not delete the host's participant on domain %d: an "
          "entity of it was left",
          domain_id);
    }
  }

  void Write(WriterChannel& channel, void* sample) {
    channel.writer->write(sample);
    channel.written.fetch_add(1, std::memory_order_relaxed);
    if (channel.deadline_missed.exchange(false)) {
      Logger("dds").Info("topic \"%s\": this host writes again", channel.topic->name().c_str());
    }
  }

  void PublishQueued() {
    for (auto& entry : writers) {
      // A named reference, not a structured binding: clang 14 (the fuzz build) cannot capture one.
      WriterChannel& channel = *entry.second;
      while (channel.queue->PopOne([&](void* sample) { Write(channel, sample); })) {
      }
    }
  }

  void SignalPublisher() {
    if (!publisher_signalled.exchange(true, std::memory_order_seq_cst)) {
      const std::uint64_t one = 1;
      [[maybe_unused]] const ssize_t written = write(publisher_fd, &one, sizeof one);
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

  void Flush() {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point deadline = Clock::now() + std::chrono::seconds(1);
    // What still waits in the queues goes first.
    if (publisher_thread.joinable()) {
      for (;;) {
        bool queued = false;
        for (const auto& [topic, channel] : writers) queued |= !channel->queue->empty();
        if (!queued || Clock::now() >= deadline) break;
        SignalPublisher();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    } else {
      PublishQueued();
    }
    for (const auto& [topic, channel] : writers) {
      if (!channel->reliable) continue;
      const auto left =
          std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now());
      if (left.count() <= 0) break;
      channel->writer->wait_for_acknowledgments(DurationOf(left.count()));
    }
  }

  Status RegisterType(const TypeSupport& type) {
    const std::string name(type.name);
    if (registered_types.count(name) != 0) return Status::Ok();
    // The participant keeps the TypeSupport, and so the TopicDataType, for its lifetime.
    dds::TypeSupport support(MakeTopicDataType(type).release());
    if (support.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      return Status::Unavailable("Fast DDS refused to register type " + name);
    }
    registered_types.insert(name);
    return Status::Ok();
  }

  Status TopicFor(const std::string& name, const TypeSupport& type, dds::Topic*& topic) {
    PLEXUS_RETURN_IF_ERROR(RegisterType(type));
    auto it = topics.find(name);
    if (it != topics.end()) {
      topic = it->second;
      return Status::Ok();
    }
    topic = participant->create_topic(name, std::string(type.name), dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) {
      return Status::Unavailable("Fast DDS could not create topic \"" + name + "\" of type " +
                                 std::string(type.name));
    }
    topics.emplace(name, topic);
    return Status::Ok();
  }

  // A writer numbers its samples 1, 2, ... (TopicBuffer::Write), so a jump forward is samples
  // that never came: dropped by a best-effort link, overwritten in a reliable writer's history
  // before they were repaired, skipped by its full queue, or written while this reader was cut
  // off. A newly matched writer (a restarted one starts again at 1) starts the count afresh;
  // from the same writer, a number that does not go forward came out of order (or twice).
  void CountGap(ReaderChannel& channel, void* sample) {
    const TypeSupport& type = channel.topic->type();
    if (!type.has_header) return;
    const std::uint64_t seq = type.header_seq(sample);
    // A writer that matched this reader late wrote its earlier samples to nobody.
    const bool fresh = channel.new_writer.exchange(false, std::memory_order_acq_rel);
    if (!fresh && seq > channel.last_seq + 1) {
      const std::uint64_t missing = seq - channel.last_seq - 1;
      if (channel.gaps.fetch_add(1, std::memory_order_relaxed) == 0) {
        Logger("dds").Warn(
            "topic \"%s\": %llu samples lost before sample %llu arrived (its writer's "
            "sequence numbers skipped them); the run's end reports all losses",
            channel.topic->name().c_str(), static_cast<unsigned long long>(missing),
            static_cast<unsigned long long>(seq));
      }
      channel.samples_lost.fetch_add(missing, std::memory_order_relaxed);
    } else if (!fresh && seq <= channel.last_seq) {
      channel.out_of_order.fetch_add(1, std::memory_order_relaxed);
      return;  // the gap it leaves behind was counted already
    }
    channel.last_seq = seq;
  }

  void OnDataAvailable(ReaderChannel& channel, dds::DataReader* reader) {
    channel.pending.fetch_add(1, std::memory_order_acq_rel);
    if (channel.draining.exchange(true, std::memory_order_acq_rel)) return;  // it sees pending
    bool any = false;
    for (;;) {
      channel.pending.store(0, std::memory_order_release);
      dds::SampleInfo info;
      for (;;) {
        void* slot = channel.queue->ProducerSlot();
        if (reader->take_next_sample(slot, &info) != ReturnCode_t::RETCODE_OK) break;
        if (!info.valid_data) continue;
        CountGap(channel, slot);
        channel.queue->Commit(slot);
        any = true;
      }
      channel.draining.store(false, std::memory_order_release);
      if (channel.pending.load(std::memory_order_acquire) == 0 ||
          channel.draining.exchange(true, std::memory_order_acq_rel)) {
        break;
      }
    }
    if (!any) return;
    if (channel.lost.exchange(false, std::memory_order_acq_rel) &&
        channel.deadline_missed.exchange(false)) {
      Logger("dds").Info("topic \"%s\": samples again (%llu deadlines missed in all)",
                         channel.topic->name().c_str(),
                         static_cast<unsigned long long>(channel.missed_deadlines.load()));
    }
    channel.deadline_missed.store(false);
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

Result<std::unique_ptr<DdsBridge>> DdsBridge::Create(const DdsBridgeOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->domain_id = options.domain_id;
  impl->graph_name = options.graph_name;
  impl->wait_when_full = options.wait_when_full;
  impl->wake_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);

  dds::DomainParticipantQos qos =
      ParticipantQos(options.graph_name, kRoleHost, options.discovery, options.security);
  if (options.statistics) {
    qos.properties().properties().emplace_back(
        "fastdds.statistics",
        "HISTORY_LATENCY_TOPIC;NETWORK_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;"
        "SUBSCRIPTION_THROUGHPUT_TOPIC;RTPS_SENT_TOPIC;RTPS_LOST_TOPIC;HEARTBEAT_COUNT_TOPIC;"
        "ACKNACK_COUNT_TOPIC;NACKFRAG_COUNT_TOPIC;GAP_COUNT_TOPIC;DATA_COUNT_TOPIC;"
        "RESENT_DATAS_TOPIC;SAMPLE_DATAS_TOPIC;PDP_PACKETS_TOPIC;EDP_PACKETS_TOPIC;"
        "DISCOVERY_TOPIC;PHYSICAL_DATA_TOPIC");
  }
  // The directory hears of participants only; each endpoint has a listener of its own.
  impl->participant = dds::DomainParticipantFactory::get_instance()->create_participant(
      options.domain_id, qos, &impl->peers, dds::StatusMask::none());
  if (impl->participant == nullptr) {
    return Status::Unavailable("Fast DDS could not create a participant on domain " +
                               std::to_string(options.domain_id) + " (see Fast DDS' error above)");
  }
  impl->publisher = impl->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  impl->subscriber = impl->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (impl->publisher == nullptr || impl->subscriber == nullptr) {
    return Status::Unavailable("Fast DDS could not create a publisher or subscriber");
  }

  // The log topic: keyed by nothing, best effort, a little history for late joiners.
  dds::Topic* log_topic = nullptr;
  PLEXUS_RETURN_IF_ERROR(
      impl->TopicFor(kLogTopic, TypeSupportFor<plexus::msg::LogEntry>(), log_topic));
  dds::DataWriterQos log_qos = dds::DATAWRITER_QOS_DEFAULT;
  log_qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  log_qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  log_qos.history().depth = 100;
  log_qos.data_sharing().off();
  impl->log_writer = impl->publisher->create_datawriter(log_topic, log_qos);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  impl->log_entry.host(host);
  return std::unique_ptr<DdsBridge>(new DdsBridge(std::move(impl)));
}

Status DdsBridge::AddWriter(TopicBuffer& topic, const graph::QosSpec& spec, WriterOptions options) {
  dds::Topic* dds_topic = nullptr;
  PLEXUS_RETURN_IF_ERROR(impl_->TopicFor(topic.name(), topic.type(), dds_topic));
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  ApplyTopicQos(spec, qos);
  auto channel = std::make_unique<Impl::WriterChannel>();
  channel->topic = &topic;
  channel->reliable = spec.reliability == graph::Reliability::kReliable;
  channel->droppable = options.droppable;
  channel->deadline_ns = spec.deadline_ns;
  channel->published = topic.written();
  channel->queue = std::make_unique<SampleQueue>(
      topic.type(), std::max<std::size_t>(64, 2 * static_cast<std::size_t>(spec.depth)));
  channel->listener = std::make_unique<Impl::WriterListener>();
  channel->listener->channel = channel.get();
  dds::DataWriter* writer = impl_->publisher->create_datawriter(
      dds_topic, qos, channel->listener.get(),
      dds::StatusMask::offered_deadline_missed()
          << dds::StatusMask::offered_incompatible_qos() << dds::StatusMask::publication_matched());
  if (writer == nullptr) {
    return Status::Unavailable("Fast DDS could not create a writer for topic \"" + topic.name() +
                               "\"");
  }
  channel->writer = writer;
  impl_->writers[&topic] = std::move(channel);
  if (!impl_->publisher_thread.joinable()) impl_->StartPublisher();
  return Status::Ok();
}

Status DdsBridge::AddReader(TopicBuffer& topic, const graph::QosSpec& spec) {
  dds::Topic* dds_topic = nullptr;
  PLEXUS_RETURN_IF_ERROR(impl_->TopicFor(topic.name(), topic.type(), dds_topic));
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  ApplyTopicQos(spec, qos);
  auto channel = std::make_unique<Impl::ReaderChannel>();
  channel->impl = impl_.get();
  channel->topic = &topic;
  channel->deadline_ns = spec.deadline_ns;
  channel->liveliness_ns = spec.liveliness_ns;
  // Room for a burst of several ticks' worth of samples between two executor wake-ups.
  channel->queue = std::make_unique<SampleQueue>(
      topic.type(), std::max<std::size_t>(64, 2 * static_cast<std::size_t>(spec.depth)));
  Impl::ReaderChannel* raw_channel = channel.get();
  impl_->readers.push_back(std::move(channel));
  // The channel is complete before the reader exists: its listener may fire at once.
  dds::DataReader* reader = impl_->subscriber->create_datareader(
      dds_topic, qos, raw_channel,
      dds::StatusMask::data_available()
          << dds::StatusMask::subscription_matched() << dds::StatusMask::liveliness_changed()
          << dds::StatusMask::requested_deadline_missed()
          << dds::StatusMask::requested_incompatible_qos());
  if (reader == nullptr) {
    return Status::Unavailable("Fast DDS could not create a reader for topic \"" + topic.name() +
                               "\"");
  }
  raw_channel->reader = reader;
  return Status::Ok();
}

bool DdsBridge::Import() {
  bool more = false;
  for (auto& channel : impl_->readers) {
    TopicBuffer& topic = *channel->topic;
    more |= channel->queue->PopOne([&](const void* sample) { topic.WriteReceived(sample); });
    // After the pop: a sample that came after the loss has cleared it.
    topic.set_source_lost(channel->lost.load(std::memory_order_acquire));
  }
  return more;
}

void DdsBridge::Export(TopicBuffer& topic) {
  auto it = impl_->writers.find(&topic);
  if (it == impl_->writers.end()) return;
  Impl::WriterChannel& channel = *it->second;
  if (channel.published == topic.written()) return;
  // No reader matched: every endpoint is volatile, so a sample written now would reach nobody,
  // not even a reader that matches later. Skipping it (as eCAL does without subscribers) spares a
  // lockstep run the copy, the serialization and the history of every sample of every topic. A
  // topic with a deadline is still written: the deadline promises writes, and a skipped one would
  // be reported missed.
  if (channel.deadline_ns == 0 && channel.matched_readers.load(std::memory_order_acquire) == 0) {
    channel.published = topic.written();
    return;
  }
  std::uint64_t next = std::max(channel.published + 1, topic.oldest());
  // Direct only when nothing older waits in the queue (it empties after each write), so samples
  // of one topic never overtake each other.
  if (publishing_inline && channel.queue->empty()) {
    for (; next <= topic.written(); ++next) {
      impl_->Write(channel, const_cast<void*>(topic.Sample(next)));
    }
    channel.published = topic.written();
    return;
  }
  for (; next <= topic.written(); ++next) {
    if (impl_->wait_when_full && !channel.droppable) {
      // Lockstep is not real time: wait for the publisher thread rather than lose the sample.
      while (channel.queue->full()) {
        impl_->SignalPublisher();
        sched_yield();
      }
    }
    if (channel.droppable && channel.queue->full()) continue;
    void* slot = channel.queue->ProducerSlot();
    topic.type().copy(slot, topic.Sample(next));
    channel.queue->Commit(slot);
  }
  channel.published = topic.written();
  // One wake-up per batch: a system call, but one that never blocks.
  impl_->SignalPublisher();
}

void DdsBridge::WriteNow(TopicBuffer& topic, const void* sample) {
  auto it = impl_->writers.find(&topic);
  if (it == impl_->writers.end()) return;
  impl_->Write(*it->second, const_cast<void*>(sample));
}

void DdsBridge::Flush() { impl_->Flush(); }

dds::DomainParticipant& DdsBridge::participant() { return *impl_->participant; }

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

std::vector<DdsBridge::TopicLoss> DdsBridge::losses() const {
  std::vector<TopicLoss> losses;
  for (const auto& channel : impl_->readers) {
    const std::uint64_t lost = channel->samples_lost.load(std::memory_order_relaxed);
    const std::uint64_t late = channel->out_of_order.load(std::memory_order_relaxed);
    if (lost + late == 0) continue;
    losses.push_back(
        {channel->topic->name(), lost, channel->gaps.load(std::memory_order_relaxed), late});
  }
  return losses;
}

std::uint64_t DdsBridge::samples_written() const {
  std::uint64_t written = 0;
  for (const auto& [topic, channel] : impl_->writers) {
    written += channel->written.load(std::memory_order_relaxed);
  }
  return written;
}

std::uint64_t DdsBridge::dropped_sent() const {
  std::uint64_t dropped = 0;
  for (const auto& [topic, channel] : impl_->writers) dropped += channel->queue->dropped();
  return dropped;
}

}  // namespace plexus::internal
