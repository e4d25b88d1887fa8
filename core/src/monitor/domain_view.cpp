#include "monitor/domain_view.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <map>
#include <mutex>
#include <set>

#include "monitor/dds_qos.h"
#include "monitor/type_discovery.h"
#include "util/dds_identity.h"

namespace plexus::monitor {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

std::string VendorName(const rtps::VendorId_t& vendor) {
  const unsigned code = (static_cast<unsigned>(vendor[0]) << 8) | vendor[1];
  switch (code) {
    case 0x0101:
      return "RTI Connext DDS";
    case 0x0102:
      return "ADLINK OpenSplice";
    case 0x0103:
      return "OpenDDS";
    case 0x010f:
      return "eProsima Fast DDS";
    case 0x0110:
      return "Eclipse Cyclone DDS";
    default: {
      char text[16];
      std::snprintf(text, sizeof text, "vendor %02x.%02x", vendor[0], vendor[1]);
      return text;
    }
  }
}

ParticipantInfo DescribeParticipant(const rtps::ParticipantProxyData& data) {
  ParticipantInfo info;
  info.guid_prefix = FormatGuidPrefix(data.m_guid.guidPrefix.value);
  info.name = data.m_participantName.to_string();
  info.vendor = VendorName(data.m_VendorId);
  const std::vector<rtps::octet>& user_data = data.m_userData.data_vec();
  const auto identity =
      internal::ParsePlexusIdentity(std::string(user_data.begin(), user_data.end()));
  if (identity.count("plexus") != 0) {
    const auto role = identity.find("role");
    info.supervisor = role != identity.end() && role->second == internal::kRoleSupervisor;
    info.plexus = !info.supervisor;
    if (auto it = identity.find("graph"); it != identity.end()) info.graph = it->second;
    if (auto it = identity.find("host"); it != identity.end()) info.host = it->second;
    if (auto it = identity.find("pid"); it != identity.end())
      info.pid = std::atoi(it->second.c_str());
  }
  // Fast DDS sends these when its statistics module is built in (Debian's is); the host comes
  // as "name:<numeric id>".
  for (const auto& property : data.m_properties) {
    const std::string name = property.first();
    const std::string value = property.second();
    if (name == "fastdds.physical_data.host" && info.host.empty()) {
      const std::size_t colon = value.rfind(':');
      const bool numeric_suffix =
          colon != std::string::npos && colon + 1 < value.size() &&
          value.find_first_not_of("0123456789", colon + 1) == std::string::npos;
      info.host = numeric_suffix ? value.substr(0, colon) : value;
    }
    if (name == "fastdds.physical_data.process" && info.pid == 0) {
      info.pid = std::atoi(value.c_str());
    }
  }
  return info;
}

template <typename ProxyData>
EndpointInfo DescribeEndpoint(EndpointKind kind, const ProxyData& data) {
  EndpointInfo info;
  info.kind = kind;
  info.participant_guid_prefix = FormatGuidPrefix(data.guid().guidPrefix.value);
  info.guid = FormatGuid(data.guid().guidPrefix.value, data.guid().entityId.value);
  info.topic = data.topicName().to_string();
  info.type_name = data.typeName().to_string();
  info.keyed = data.topicKind() == rtps::WITH_KEY;
  info.qos = EndpointQosOf(data.m_qos, info.topic, info.type_name);
  info.announces_type = data.has_type_information() || data.has_type();
  return info;
}

}  // namespace

std::string FormatGuidPrefix(const unsigned char (&prefix)[12]) {
  std::string text;
  char byte[4];
  for (int i = 0; i < 12; ++i) {
    std::snprintf(byte, sizeof byte, i == 0 ? "%02x" : ".%02x", prefix[i]);
    text += byte;
  }
  return text;
}

std::string FormatGuid(const unsigned char (&prefix)[12], const unsigned char (&entity)[4]) {
  char text[16];
  std::snprintf(text, sizeof text, "|%02x.%02x.%02x.%02x", entity[0], entity[1], entity[2],
                entity[3]);
  return FormatGuidPrefix(prefix) + text;
}

const ParticipantInfo* DomainSnapshot::FindParticipant(std::string_view guid_prefix) const {
  for (const ParticipantInfo& participant : participants) {
    if (participant.guid_prefix == guid_prefix) return &participant;
  }
  return nullptr;
}

std::vector<const EndpointInfo*> DomainSnapshot::WritersOf(std::string_view topic) const {
  std::vector<const EndpointInfo*> found;
  for (const EndpointInfo& endpoint : endpoints) {
    if (endpoint.kind == EndpointKind::kWriter && endpoint.topic == topic)
      found.push_back(&endpoint);
  }
  return found;
}

std::vector<const EndpointInfo*> DomainSnapshot::ReadersOf(std::string_view topic) const {
  std::vector<const EndpointInfo*> found;
  for (const EndpointInfo& endpoint : endpoints) {
    if (endpoint.kind == EndpointKind::kReader && endpoint.topic == topic)
      found.push_back(&endpoint);
  }
  return found;
}

std::vector<std::string> DomainSnapshot::Topics() const {
  std::set<std::string> names;
  for (const EndpointInfo& endpoint : endpoints) names.insert(endpoint.topic);
  return {names.begin(), names.end()};
}

struct DomainView::Impl final : public dds::DomainParticipantListener {
  dds::DomainParticipant* participant = nullptr;
  std::string own_prefix;
  TypeDiscovery types;

  mutable std::mutex mutex;
  mutable std::condition_variable changed;
  // Keyed by GUID, so that a changed QoS replaces the old entry.
  std::map<std::string, ParticipantInfo> participants;
  std::map<std::string, EndpointInfo> endpoints;

  ~Impl() override {
    if (participant != nullptr) {
      // No more callbacks into this object once it starts going away.
      participant->set_listener(nullptr);
      participant->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    }
  }

  bool IsOwn(const rtps::GuidPrefix_t& prefix) const {
    return FormatGuidPrefix(prefix.value) == own_prefix;
  }

  void on_participant_discovery(dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    if (IsOwn(info.info.m_guid.guidPrefix)) return;
    types.OnParticipantDiscovery(info);
    const std::string prefix = FormatGuidPrefix(info.info.m_guid.guidPrefix.value);
    {
      std::lock_guard lock(mutex);
      switch (info.status) {
        case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
        case rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT:
          participants[prefix] = DescribeParticipant(info.info);
          break;
        case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
        case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT:
          participants.erase(prefix);
          std::erase_if(endpoints, [&](const auto& entry) {
            return entry.second.participant_guid_prefix == prefix;
          });
          break;
        default:
          break;
      }
    }
    changed.notify_all();
  }

  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (IsOwn(info.info.guid().guidPrefix)) return;
    types.OnPublisherDiscovery(info);
    EndpointInfo endpoint = DescribeEndpoint(EndpointKind::kWriter, info.info);
    Update(std::move(endpoint), info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER);
  }

  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    if (IsOwn(info.info.guid().guidPrefix)) return;
    EndpointInfo endpoint = DescribeEndpoint(EndpointKind::kReader, info.info);
    Update(std::move(endpoint), info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER);
  }

  void on_type_discovery(dds::DomainParticipant*, const rtps::SampleIdentity&,
                         const eprosima::fastrtps::string_255&,
                         const eprosima::fastrtps::types::TypeIdentifier*,
                         const eprosima::fastrtps::types::TypeObject* object,
                         eprosima::fastrtps::types::DynamicType_ptr dynamic_type) override {
    types.OnTypeDiscovery(object, dynamic_type);
    changed.notify_all();
  }

  void on_type_information_received(
      dds::DomainParticipant* from, const eprosima::fastrtps::string_255,
      const eprosima::fastrtps::string_255 type_name,
      const eprosima::fastrtps::types::TypeInformation& type_information) override {
    types.OnTypeInformationReceived(from, type_name, type_information);
    changed.notify_all();
  }

  void Update(EndpointInfo endpoint, bool removed) {
    {
      std::lock_guard lock(mutex);
      if (removed) {
        endpoints.erase(endpoint.guid);
      } else {
        std::string guid = endpoint.guid;
        endpoints[guid] = std::move(endpoint);
      }
    }
    changed.notify_all();
  }

  DomainSnapshot SnapshotLocked() const {
    DomainSnapshot snapshot;
    for (const auto& [prefix, participant] : participants)
      snapshot.participants.push_back(participant);
    for (const auto& [guid, endpoint] : endpoints) snapshot.endpoints.push_back(endpoint);
    return snapshot;
  }
};

DomainView::DomainView(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DomainView::~DomainView() = default;

Result<std::unique_ptr<DomainView>> DomainView::Create(const DomainViewOptions& options) {
  auto impl = std::make_unique<Impl>();
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(options.participant_name);
  // UDP only, as Plexus hosts: it reaches every participant on the machine and the network.
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.push_back(
      std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  TypeDiscovery::Configure(qos);
  internal::ApplyDiscovery(options.discovery, /*sees_everything=*/true, qos);
  internal::ApplySecurity(options.security, qos);
  // The listener is set before the participant is enabled, so no discovery event is missed.
  dds::DomainParticipantFactoryQos factory_qos;
  auto* factory = dds::DomainParticipantFactory::get_instance();
  factory->get_qos(factory_qos);
  const bool autoenable = factory_qos.entity_factory().autoenable_created_entities;
  factory_qos.entity_factory().autoenable_created_entities = false;
  factory->set_qos(factory_qos);
  impl->participant =
      factory->create_participant(options.domain_id, qos, impl.get(), dds::StatusMask::none());
  factory_qos.entity_factory().autoenable_created_entities = autoenable;
  factory->set_qos(factory_qos);
  if (impl->participant == nullptr) {
    return Status::Unavailable("Fast DDS could not create a participant on domain " +
                               std::to_string(options.domain_id));
  }
  impl->own_prefix = FormatGuidPrefix(impl->participant->guid().guidPrefix.value);
  if (impl->participant->enable() != ReturnCode_t::RETCODE_OK) {
    return Status::Unavailable("Fast DDS could not enable its participant on domain " +
                               std::to_string(options.domain_id));
  }
  return std::unique_ptr<DomainView>(new DomainView(std::move(impl)));
}

DomainSnapshot DomainView::Snapshot() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->SnapshotLocked();
}

DomainSnapshot DomainView::WaitUntil(const std::function<bool(const DomainSnapshot&)>& done,
                                     std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock lock(impl_->mutex);
  for (;;) {
    DomainSnapshot snapshot = impl_->SnapshotLocked();
    if (done(snapshot)) return snapshot;
    // Also re-checked every 100 ms: `done` may depend on more than discovery (types).
    const auto wake =
        std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
    if (std::chrono::steady_clock::now() >= deadline) return snapshot;
    impl_->changed.wait_until(lock, wake);
  }
}

eprosima::fastdds::dds::DomainParticipant& DomainView::participant() { return *impl_->participant; }
TypeDiscovery& DomainView::types() { return impl_->types; }

}  // namespace plexus::monitor
