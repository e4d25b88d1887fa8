#include "util/dds_discovery.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace plexus::internal {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using ::testing::ElementsAre;

TEST(DdsDiscoveryTest, ParsesServerListsAsRosDiscoveryServerDoes) {
  std::vector<std::string> servers;
  EXPECT_EQ(ParseDiscoveryServers("10.0.0.1:11811", servers), "");
  EXPECT_THAT(servers, ElementsAre("10.0.0.1:11811"));
  // ';' or ',', spaces ignored, the default port, empty places keep the ids of the next ones.
  EXPECT_EQ(ParseDiscoveryServers(" ; 10.0.0.2, 10.0.0.3:12000;", servers), "");
  EXPECT_THAT(servers, ElementsAre("", "10.0.0.2:11811", "10.0.0.3:12000"));
  EXPECT_EQ(ParseDiscoveryServers("robot:11811", servers),
            "server \"robot:11811\": not an IPv4 address with an optional port, such as "
            "10.0.0.1:11811");
  EXPECT_EQ(ParseDiscoveryServers("10.0.0.1:70000", servers),
            "server \"10.0.0.1:70000\": the port is not an integer in [1, 65535]");
  EXPECT_EQ(ParseDiscoveryServers("10.0.0.1:", servers),
            "server \"10.0.0.1:\": the port is not an integer in [1, 65535]");
  EXPECT_EQ(ParseDiscoveryServers(";;", servers), "no server: give at least one IP[:PORT]");
}

TEST(DdsDiscoveryTest, ParsesPeerListsAsRosStaticPeersDoes) {
  std::vector<std::string> peers;
  EXPECT_EQ(ParseStaticPeers("10.0.0.2;10.0.0.3, 192.168.1.7", peers), "");
  EXPECT_THAT(peers, ElementsAre("10.0.0.2", "10.0.0.3", "192.168.1.7"));
  EXPECT_EQ(ParseStaticPeers("10.0.0.2:7400", peers),
            "peer \"10.0.0.2:7400\": not an IPv4 address, such as 10.0.0.2");
  EXPECT_EQ(ParseStaticPeers("", peers), "no peer: give at least one IPv4 address");
}

TEST(DdsDiscoveryTest, LeasesRunFromTenMillisecondsToAnHour) {
  EXPECT_EQ(CheckDiscoveryLease(10'000'000), "");
  EXPECT_EQ(CheckDiscoveryLease(3600 * kNsPerSecond), "");
  EXPECT_EQ(CheckDiscoveryLease(9'500'000),
            "participant lease 9.5 ms is not between 10 ms and an hour");
  EXPECT_EQ(CheckDiscoveryLease(3600 * kNsPerSecond + 1'000'000),
            "participant lease 3600001 ms is not between 10 ms and an hour");
}

TEST(DdsDiscoveryTest, SimpleKeepsFastDdsDefaultsButTheLease) {
  dds::DomainParticipantQos qos;
  ApplyDiscovery({.lease_ns = 1'000'000'000}, false, qos);
  const auto& config = qos.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(config.discoveryProtocol, rtps::DiscoveryProtocol_t::SIMPLE);
  EXPECT_EQ(config.leaseDuration, eprosima::fastrtps::Duration_t(1, 0));
  EXPECT_EQ(config.leaseDuration_announcementperiod,
            eprosima::fastrtps::Duration_t(0, 250'000'000));
  EXPECT_TRUE(qos.wire_protocol().builtin.initialPeersList.empty());
}

TEST(DdsDiscoveryTest, AServerMakesHostsClientsAndToolsSuperClientsWithTheServersIds) {
  const DiscoverySpec spec{.mode = DiscoveryMode::kServer, .servers = {"", "10.0.0.2:11900"}};
  dds::DomainParticipantQos host;
  ApplyDiscovery(spec, false, host);
  EXPECT_EQ(host.wire_protocol().builtin.discovery_config.discoveryProtocol,
            rtps::DiscoveryProtocol_t::CLIENT);
  dds::DomainParticipantQos tool;
  ApplyDiscovery(spec, true, tool);
  const auto& config = tool.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(config.discoveryProtocol, rtps::DiscoveryProtocol_t::SUPER_CLIENT);
  ASSERT_EQ(config.m_DiscoveryServers.size(), 1u);
  const rtps::RemoteServerAttributes& server = config.m_DiscoveryServers.front();
  rtps::GuidPrefix_t id1;
  rtps::get_server_client_default_guidPrefix(1, id1);
  EXPECT_EQ(server.guidPrefix, id1);  // its place in the list
  ASSERT_EQ(server.metatrafficUnicastLocatorList.size(), 1u);
  const rtps::Locator_t& locator = *server.metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(rtps::IPLocator::ip_to_string(locator), "10.0.0.2");
  EXPECT_EQ(locator.port, 11900u);
}

TEST(DdsDiscoveryTest, StaticPeersAreInitialPeersBesideTheMulticastGroup) {
  dds::DomainParticipantQos qos;
  auto transport = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  qos.transport().user_transports.push_back(transport);
  ApplyDiscovery({.mode = DiscoveryMode::kStatic, .peers = {"10.0.0.2", "10.0.0.3"}}, false, qos);
  std::vector<std::string> peers;
  for (const rtps::Locator_t& locator : qos.wire_protocol().builtin.initialPeersList) {
    peers.push_back(rtps::IPLocator::ip_to_string(locator) + ":" + std::to_string(locator.port));
  }
  EXPECT_THAT(peers, ElementsAre("239.255.0.1:0", "10.0.0.2:0", "10.0.0.3:0"));
  EXPECT_EQ(transport->maxInitialPeersRange, 16u);
}

}  // namespace
}  // namespace plexus::internal
