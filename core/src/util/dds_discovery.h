// How a Plexus participant finds the others (docs/deployment.md, "Discovery"): Fast DDS' simple
// discovery (SPDP multicast, the default), a discovery server, or a static list of peers for
// networks without multicast; and its participant lease, after which a silent peer is dropped.
// The graph's <discovery> element (docs/graph-format.md) and the DDS tools' --discovery-server,
// --static-peers and --lease (ROS_DISCOVERY_SERVER, ROS_STATIC_PEERS) say it with the same text.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "plexus/time.h"

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace plexus::internal {

enum class DiscoveryMode { kSimple, kServer, kStatic };

struct DiscoverySpec {
  DiscoveryMode mode = DiscoveryMode::kSimple;
  // kServer: "IP:PORT" per server, its place in the list its id (fast-discovery-server -i), ""
  // for an id skipped; as ROS_DISCOVERY_SERVER.
  std::vector<std::string> servers;
  // kStatic: the IPv4 addresses of the other machines, as ROS_STATIC_PEERS.
  std::vector<std::string> peers;
  // The participant lease, announced four times per lease; 0 keeps Fast DDS' 20 s (3 s).
  TimeNs lease_ns = 0;
};

// Parses a server list, "IP[:PORT]" entries separated by ';' (as ROS_DISCOVERY_SERVER) or ',',
// the port 11811 when left out, into `servers` (normalised to "IP:PORT"). "" when it is valid,
// else a sentence naming the bad entry.
std::string ParseDiscoveryServers(std::string_view text, std::vector<std::string>& servers);
// Parses a peer list, IPv4 addresses separated by ';' (as ROS_STATIC_PEERS) or ','.
std::string ParseStaticPeers(std::string_view text, std::vector<std::string>& peers);
// Why `lease_ns` is no usable lease (10 ms to an hour), or "".
std::string CheckDiscoveryLease(TimeNs lease_ns);

// Sets `qos` to discover as `discovery` says. `sees_everything`: a tool, which must learn every
// endpoint, is a super client of the server; a host, a client, learns only those it matches.
void ApplyDiscovery(const DiscoverySpec& discovery, bool sees_everything,
                    eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace plexus::internal
