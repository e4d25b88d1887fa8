// What the DDS tools see of a domain: one participant of their own that listens to discovery and
// keeps the live graph of every other participant, writer and reader on the domain, whatever
// wrote them (Plexus hosts, plain Fast DDS applications, other vendors). The `plexus topic`,
// `node`, `graph`, `record` and `play` verbs all start from a DomainView.
//
// Example:
//   auto view = monitor::DomainView::Create({.domain_id = 7});
//   if (!view.ok()) return report(view.message());
//   DomainSnapshot graph = (*view)->WaitUntil(
//       [](const DomainSnapshot& s) { return !s.WritersOf("setpoint").empty(); }, deadline);
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "monitor/qos_match.h"
#include "plexus/result.h"
#include "util/dds_discovery.h"
#include "util/dds_security.h"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace plexus::monitor {

class TypeDiscovery;

struct ParticipantInfo {
  std::string guid_prefix;  // "01.0f.5a.3c.21.10.00.00.01.00.00.00"
  std::string name;         // the participant's name ("plexus/closed_loop"), may be empty
  std::string vendor;       // "eProsima Fast DDS", "Eclipse Cyclone DDS", or the vendor id
  // Where it runs, when it says: Plexus hosts put host and pid in their user data; other Fast DDS
  // applications send both as properties when Fast DDS was built with its statistics module.
  std::string host;
  int pid = 0;          // 0: unknown
  std::string graph;    // the graph a Plexus host runs; empty for other applications
  bool plexus = false;  // a Plexus host
  // The supervisor of a Plexus host (the `plexus run` process that forked it): its writers
  // appear only when the host has died, to publish its safe values.
  bool supervisor = false;
};

enum class EndpointKind { kWriter, kReader };

struct EndpointInfo {
  EndpointKind kind = EndpointKind::kWriter;
  std::string guid;  // "<participant prefix>|<entity id>"
  std::string participant_guid_prefix;
  std::string topic;
  std::string type_name;
  bool keyed = false;
  EndpointQos qos;
  // Whether discovery carried a type object or type information for it (type discovery).
  bool announces_type = false;
};

struct DomainSnapshot {
  std::vector<ParticipantInfo> participants;
  std::vector<EndpointInfo> endpoints;

  const ParticipantInfo* FindParticipant(std::string_view guid_prefix) const;
  std::vector<const EndpointInfo*> WritersOf(std::string_view topic) const;
  std::vector<const EndpointInfo*> ReadersOf(std::string_view topic) const;
  // Every topic with at least one endpoint, sorted.
  std::vector<std::string> Topics() const;
};

struct DomainViewOptions {
  int domain_id = 0;
  std::string participant_name = "plexus/tool";
  internal::DiscoverySpec discovery;
  internal::SecuritySpec security;  // the tool's enclave; none: not secured
};

class DomainView {
 public:
  // Creates the tool's participant; an error names the domain.
  static Result<std::unique_ptr<DomainView>> Create(const DomainViewOptions& options);
  ~DomainView();
  DomainView(const DomainView&) = delete;
  DomainView& operator=(const DomainView&) = delete;

  // The graph as discovered so far, without the tool's own participant and endpoints.
  DomainSnapshot Snapshot() const;
  // Waits until `done` holds for the graph (checked at every discovery event) or `deadline`
  // passes; returns the last graph either way.
  DomainSnapshot WaitUntil(const std::function<bool(const DomainSnapshot&)>& done,
                           std::chrono::steady_clock::time_point deadline) const;

  eprosima::fastdds::dds::DomainParticipant& participant();
  TypeDiscovery& types();

  struct Impl;

 private:
  explicit DomainView(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// "01.0f.5a.3c.21.10.00.00.01.00.00.00", as in Fast DDS' own logs.
std::string FormatGuidPrefix(const unsigned char (&prefix)[12]);
// An endpoint: "<prefix>|00.00.01.03", as EndpointInfo::guid.
std::string FormatGuid(const unsigned char (&prefix)[12], const unsigned char (&entity)[4]);

}  // namespace plexus::monitor
