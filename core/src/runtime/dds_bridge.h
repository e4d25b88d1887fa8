// The Fast DDS side of a host: one DomainParticipant, a DataWriter per exported topic written in
// this process, a DataReader per topic read here but written elsewhere.
//
// Settings chosen from the Fast DDS 2.9 hazards measured on our machines (docs/architecture.md,
// "Fast DDS settings, and why"), which this bridge must survive:
// - data sharing off on every endpoint, and types declared not plain, so Fast DDS never turns it
//   on by itself (a reader segfaulted under a flood; it also bypasses the transport choice);
// - UDPv4 as the only transport (SHM-only readers stalled under overload); on loopback the
//   default transports were 6-26 % faster at the median but worse at p99 (docs/performance.md);
// - no type objects announced (Cyclone rejects Fast DDS 2.9's TypeInformation, which breaks
//   Cyclone -> Plexus); plain @final types interoperate both ways without them;
// - received samples are queued by the listener and moved into topics by the executor, so no
//   component ever runs inside Fast DDS on its behalf without the executor's token;
// - samples to publish are copied by the executor into a queue that a publisher thread hands to
//   DataWriter::write(), which allocates: the executor thread never calls Fast DDS;
// - when the executor is idle, the ticks that received samples trigger run on the listener's
//   thread (Executor::RunReceivedTicks), and what they write is written there directly: a reply
//   then costs no thread wake-up, as with a raw listener. Ticks never run on two threads at once;
// - a topic that no reader has matched is not written at all (its samples would reach nobody).
//
// Peers. Every reader watches its writers: a writer whose liveliness lease expires, that
// unmatches, or that misses the topic's deadline makes the topic's source lost (the reading
// components' required inputs hold them, component.h) until the next sample; each of these, an
// incompatible QoS and a participant whose lease expired is logged, naming the peer.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "graph/graph_spec.h"
#include "log_service.h"
#include "plexus/result.h"
#include "plexus/status.h"
#include "plexus/topic_buffer.h"
#include "runtime/executor.h"
#include "util/dds_security.h"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace plexus::internal {

// The topic of the host's log lines (plexus::msg::LogEntry).
inline constexpr const char* kLogTopic = "plexus/log";

struct DdsBridgeOptions {
  int domain_id = 0;
  std::string graph_name;
  DiscoverySpec discovery;  // the graph's <discovery>
  SecuritySpec security;    // the enclave it runs in (none: not secured)
  // Fast DDS statistics topics (for eProsima's Fast DDS Monitor).
  bool statistics = false;
  // A full queue to the publisher thread makes Export() wait (a lockstep run, which is not real
  // time) instead of dropping the sample.
  bool wait_when_full = false;
};

struct WriterOptions {
  // Samples that find the queue full are dropped, never waited for and not counted as lost:
  // only the newest matters (the graph clock).
  bool droppable = false;
};

class DdsBridge final : public TopicTransport {
 public:
  // Creates the participant; an error names the domain and Fast DDS' reason where it gives one.
  static Result<std::unique_ptr<DdsBridge>> Create(const DdsBridgeOptions& options);
  ~DdsBridge() override;

  // Before the run: endpoints for one topic.
  Status AddWriter(TopicBuffer& topic, const graph::QosSpec& qos, WriterOptions options = {});
  Status AddReader(TopicBuffer& topic, const graph::QosSpec& qos);

  void AttachExecutor(Executor* executor) override;
  // Also moves each DDS-fed topic's source state (lost or not) into the topic.
  bool Import() override;
  void Export(TopicBuffer& topic) override;
  int wake_fd() const override;

  // Writes `sample` (of the topic's type) on the topic's writer now, from any thread: the
  // watchdog's way of sending safe values while the executor thread is stuck.
  void WriteNow(TopicBuffer& topic, const void* sample);
  // Hands every queued sample to Fast DDS and waits, at most a second in all, until reliable
  // readers have acknowledged them (the safe values at shutdown).
  void Flush();

  // The host's participant, for the host's services that are not topics of the graph (the
  // parameter service). Their entities must be deleted before the bridge.
  eprosima::fastdds::dds::DomainParticipant& participant();

  // Publishes a log line on kLogTopic (from the log thread).
  void PublishLog(const LogLine& line);

  // Samples lost in the queues because the executor (received) or the publisher thread (sent)
  // fell behind.
  std::uint64_t dropped_received() const;
  std::uint64_t dropped_sent() const;
  // Samples of other processes' writers that never reached this one, per topic read here (those
  // with losses only): the gaps in the writers' header sequence numbers (a best-effort link's
  // drops, a reliable history overwritten before repair, an outage), and samples that came after
  // a later one. Types without a SampleHeader are not counted.
  struct TopicLoss {
    std::string topic;
    std::uint64_t samples = 0;
    std::uint64_t gaps = 0;          // times the sequence jumped
    std::uint64_t out_of_order = 0;  // samples numbered at or below one received before
  };
  std::vector<TopicLoss> losses() const;
  // Samples handed to Fast DDS: those of topics without a matched reader are not (Export()).
  std::uint64_t samples_written() const;

 private:
  struct Impl;
  explicit DdsBridge(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace plexus::internal
