#include "runtime/dds_settings.h"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/md5.h>
#include <unistd.h>

#include <mutex>
#include <string>
#include <vector>

#include "util/dds_identity.h"

namespace plexus::internal {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

class ErasedTopicDataType final : public dds::TopicDataType {
 public:
  explicit ErasedTopicDataType(const TypeSupport& type) : type_(type) {
    setName(std::string(type.name).c_str());
    std::size_t size = type.max_serialized_size;
    size += eprosima::fastcdr::Cdr::alignment(size, 4);  // possible submessage alignment
    m_typeSize = static_cast<uint32_t>(size) + 4;        // encapsulation
    m_isGetKeyDefined = type.has_key;
    key_buffer_.assign(std::max<std::size_t>(type.key_max_serialized_size, 16), 0);
    auto_fill_type_object(false);
    auto_fill_type_information(false);
  }

  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload->data), payload->max_size);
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
    return [this, data]() { return static_cast<uint32_t>(type_.serialized_size(data)) + 4u; };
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
    // Writers of one type share this object, and Fast DDS calls getKey() from the writing thread
    // outside any lock of its own: the bridge's publisher thread and the watchdog's (safe values
    // and the FAULT diagnostics of a stuck step) can be in here at once. Never the executor's
    // thread, which does not write to DDS.
    const std::lock_guard<std::mutex> lock(key_mutex_);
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

  // Never plain (see the header).
  bool is_plain() const override { return false; }
  bool is_bounded() const override { return false; }

 private:
  const TypeSupport& type_;
  std::mutex key_mutex_;  // guards key_buffer_ and md5_
  std::vector<unsigned char> key_buffer_;
  MD5 md5_;
};

dds::ReliabilityQosPolicyKind ReliabilityOf(const graph::QosSpec& qos) {
  return qos.reliability == graph::Reliability::kReliable ? dds::RELIABLE_RELIABILITY_QOS
                                                          : dds::BEST_EFFORT_RELIABILITY_QOS;
}

template <typename EndpointQos>
void ApplyQos(const graph::QosSpec& spec, EndpointQos& qos) {
  qos.reliability().kind = ReliabilityOf(spec);
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = spec.depth;
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  if (spec.deadline_ns > 0) qos.deadline().period = DurationOf(spec.deadline_ns);
  if (spec.liveliness_ns > 0) {
    qos.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = DurationOf(spec.liveliness_ns);
    // Asserted four times per lease, so that one lost announcement does not expire it.
    qos.liveliness().announcement_period = DurationOf(spec.liveliness_ns / 4);
  }
  qos.data_sharing().off();
  qos.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

}  // namespace

std::unique_ptr<dds::TopicDataType> MakeTopicDataType(const TypeSupport& type) {
  return std::make_unique<ErasedTopicDataType>(type);
}

dds::DomainParticipantQos ParticipantQos(const std::string& graph_name, const char* role,
                                         const DiscoverySpec& discovery,
                                         const SecuritySpec& security) {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  const bool supervisor = std::string(role) == kRoleSupervisor;
  qos.name("plexus/" + graph_name + (supervisor ? "/supervisor" : ""));
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const std::string identity = FormatPlexusIdentity(graph_name, host, getpid(), role);
  qos.user_data().data_vec(std::vector<rtps::octet>(identity.begin(), identity.end()));
  ApplyDiscovery(discovery, /*sees_everything=*/false, qos);
  ApplySecurity(security, qos);
  return qos;
}

eprosima::fastrtps::Duration_t DurationOf(TimeNs ns) {
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / kNsPerSecond),
                                        static_cast<uint32_t>(ns % kNsPerSecond));
}

void ApplyTopicQos(const graph::QosSpec& spec, dds::DataWriterQos& qos) {
  ApplyQos(spec, qos);
  // A reliable reader asks for a lost sample only when a heartbeat tells it what it missed, and a
  // KEEP_LAST writer can repair only what its history still holds. Fast DDS' 3 s heartbeat
  // outlasts the history of any control topic (100 samples at 200 Hz: 0.5 s): at 20 % loss such a
  // topic lost samples in every run; at 100 ms in 2 runs of 12 (1-2 samples), and with 2 s of
  // history in none of 15 (tests/cli/links_test.cpp). Fast DDS sends
  // periodic heartbeats only while a sample is unacknowledged, so a healthy link hardly sees them.
  qos.reliable_writer_qos().times.heartbeatPeriod = DurationOf(kReliableHeartbeatNs);
}
void ApplyTopicQos(const graph::QosSpec& spec, dds::DataReaderQos& qos) { ApplyQos(spec, qos); }

}  // namespace plexus::internal
