// What every Fast DDS entity of Plexus uses, the host's bridge and the supervisor's standby
// writers alike: the participant's settings and identity, one TopicDataType for any Plexus
// message type, and the graph's QoS of a topic applied the same way on writers and readers so
// that they always match.
#pragma once

#include <fastrtps/rtps/common/Time_t.h>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <memory>

#include "graph/graph_spec.h"
#include "plexus/type_support.h"
#include "util/dds_discovery.h"
#include "util/dds_security.h"

namespace plexus::internal {

// A TopicDataType for `type`, driven by its TypeSupport (it mirrors what fastddsgen's
// *PubSubType does, once for all types, so that plugins never include Fast DDS). Never plain:
// a plain type lets Fast DDS 2.9 switch on data sharing by itself.
std::unique_ptr<eprosima::fastdds::dds::TopicDataType> MakeTopicDataType(const TypeSupport& type);

// A participant named "plexus/<graph>" ("plexus/<graph>/supervisor") that says who it is in its
// user data (dds_identity.h, `role` is kRoleHost or kRoleSupervisor), on UDPv4 only: SHM-only
// readers stalled under overload, and on loopback the default transports were faster at the median
// but worse at p99. It discovers the others as the graph's <discovery> says, secured with the
// enclave's files when `security` names one (checked before, with CheckSecurity).
eprosima::fastdds::dds::DomainParticipantQos ParticipantQos(const std::string& graph_name,
                                                            const char* role,
                                                            const DiscoverySpec& discovery,
                                                            const SecuritySpec& security);

eprosima::fastrtps::Duration_t DurationOf(TimeNs ns);

// The graph's QoS of one topic (reliability, depth, deadline, liveliness), plus what every
// Plexus endpoint gets: data sharing off (a reader segfaulted under a flood with it on) and
// preallocated history; and every writer a heartbeat every kReliableHeartbeatNs, so that a
// reliable reader asks for lost samples before its writer's history overwrites them.
constexpr TimeNs kReliableHeartbeatNs = 100'000'000;
void ApplyTopicQos(const graph::QosSpec& spec, eprosima::fastdds::dds::DataWriterQos& qos);
void ApplyTopicQos(const graph::QosSpec& spec, eprosima::fastdds::dds::DataReaderQos& qos);

}  // namespace plexus::internal
