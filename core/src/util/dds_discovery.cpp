#include "util/dds_discovery.h"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>

#include <charconv>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "util/text_distance.h"

namespace plexus::internal {

namespace {

namespace rtps = eprosima::fastrtps::rtps;

constexpr TimeNs kMinLeaseNs = 10'000'000;           // 10 ms
constexpr TimeNs kMaxLeaseNs = 3600 * kNsPerSecond;  // an hour
constexpr int kMaxServers = 256;                     // a server id is one byte of its GUID prefix
constexpr uint32_t kParticipantsPerPeer = 16;

// The entries of a list separated by ';' or ',', each trimmed of spaces; one "" for "".
std::vector<std::string> Entries(std::string_view text) {
  std::vector<std::string> entries(1);
  for (const char c : text) {
    if (c == ';' || c == ',') {
      entries.emplace_back();
    } else if (c != ' ') {
      entries.back() += c;
    }
  }
  return entries;
}

bool IsIpv4(const std::string& text) {
  in_addr address{};
  return inet_pton(AF_INET, text.c_str(), &address) == 1;
}

// "5 ms", "0.5 ms": without trailing zeros.
std::string FormatMilliseconds(TimeNs ns) {
  std::string text = std::to_string(static_cast<double>(ns) / 1e6);
  text.erase(text.find_last_not_of('0') + 1);
  if (text.back() == '.') text.pop_back();
  return text + " ms";
}

eprosima::fastrtps::Duration_t Duration(TimeNs ns) {
  return {static_cast<int32_t>(ns / kNsPerSecond), static_cast<uint32_t>(ns % kNsPerSecond)};
}

}  // namespace

std::string ParseDiscoveryServers(std::string_view text, std::vector<std::string>& servers) {
  servers.clear();
  const std::vector<std::string> entries = Entries(text);
  if (entries.size() > kMaxServers) {
    return "more than " + std::to_string(kMaxServers) + " servers (an id is one byte)";
  }
  for (const std::string& entry : entries) {
    if (entry.empty()) {  // a skipped id, as in ROS_DISCOVERY_SERVER=";10.0.0.2:11811"
      servers.emplace_back();
      continue;
    }
    const std::size_t colon = entry.find(':');
    const std::string address = entry.substr(0, colon);
    int port = rtps::DEFAULT_ROS2_SERVER_PORT;
    if (colon != std::string::npos) {
      const std::string_view digits = std::string_view(entry).substr(colon + 1);
      const auto parsed = std::from_chars(digits.data(), digits.data() + digits.size(), port);
      if (parsed.ec != std::errc() || parsed.ptr != digits.data() + digits.size() || port < 1 ||
          port > 65535) {
        return "server " + util::Quoted(entry) + ": the port is not an integer in [1, 65535]";
      }
    }
    if (!IsIpv4(address)) {
      return "server " + util::Quoted(entry) +
             ": not an IPv4 address with an optional port, such as 10.0.0.1:11811";
    }
    servers.push_back(address + ":" + std::to_string(port));
  }
  while (!servers.empty() && servers.back().empty()) servers.pop_back();
  if (servers.empty()) return "no server: give at least one IP[:PORT]";
  return "";
}

std::string ParseStaticPeers(std::string_view text, std::vector<std::string>& peers) {
  peers.clear();
  for (const std::string& entry : Entries(text)) {
    if (entry.empty()) continue;
    if (!IsIpv4(entry)) {
      return "peer " + util::Quoted(entry) + ": not an IPv4 address, such as 10.0.0.2";
    }
    peers.push_back(entry);
  }
  if (peers.empty()) return "no peer: give at least one IPv4 address";
  return "";
}

std::string CheckDiscoveryLease(TimeNs lease_ns) {
  if (lease_ns < kMinLeaseNs || lease_ns > kMaxLeaseNs) {
    return "participant lease " + FormatMilliseconds(lease_ns) +
           " is not between 10 ms and an hour";
  }
  return "";
}

void ApplyDiscovery(const DiscoverySpec& discovery, bool sees_everything,
                    eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& config = qos.wire_protocol().builtin.discovery_config;
  if (discovery.lease_ns > 0) {
    config.leaseDuration = Duration(discovery.lease_ns);
    // Four announcements per lease, as the topics' liveliness: one lost does not expire it.
    config.leaseDuration_announcementperiod = Duration(discovery.lease_ns / 4);
  }
  switch (discovery.mode) {
    case DiscoveryMode::kSimple:
      break;
    case DiscoveryMode::kServer:
      config.discoveryProtocol = sees_everything ? rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                                 : rtps::DiscoveryProtocol_t::CLIENT;
      // As Fast DDS reads ROS_DISCOVERY_SERVER: the place in the list is the server's id,
      // which gives its GUID prefix (fast-discovery-server -i ID).
      for (std::size_t id = 0; id < discovery.servers.size(); ++id) {
        const std::string& entry = discovery.servers[id];
        if (entry.empty()) continue;
        rtps::RemoteServerAttributes server;
        rtps::get_server_client_default_guidPrefix(static_cast<int>(id), server.guidPrefix);
        rtps::Locator_t locator;
        const std::size_t colon = entry.find(':');
        rtps::IPLocator::setIPv4(locator, entry.substr(0, colon));
        locator.port = static_cast<uint32_t>(std::stoul(entry.substr(colon + 1)));
        server.metatrafficUnicastLocatorList.push_back(locator);
        config.m_DiscoveryServers.push_back(server);
      }
      break;
    case DiscoveryMode::kStatic: {
      // Each address is tried on the discovery ports of this many participants of the domain:
      // hosts, supervisors and tools on one machine.
      for (const auto& transport : qos.transport().user_transports) {
        transport->maxInitialPeersRange = kParticipantsPerPeer;
      }
      auto& peers = qos.wire_protocol().builtin.initialPeersList;
      // The multicast group stays, as ROS_STATIC_PEERS adds to it: where multicast works, the
      // participants of the same machine still find each other without being listed.
      rtps::Locator_t group;
      rtps::IPLocator::setIPv4(group, 239, 255, 0, 1);
      peers.push_back(group);
      for (const std::string& address : discovery.peers) {
        // Port 0: Fast DDS fills in the discovery ports of the domain's participant ids.
        rtps::Locator_t peer;
        rtps::IPLocator::setIPv4(peer, address);
        peers.push_back(peer);
      }
      break;
    }
  }
}

}  // namespace plexus::internal
