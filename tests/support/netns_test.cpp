// The network-namespace LAN of tests/support/netns.h: its hosts are separate network stacks that
// a datagram crosses, multicast crosses unless blocked, programs run inside a host, and nothing is
// left behind.
#include "support/netns.h"

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/process.h"

namespace plexus::testing {
namespace {

using ::testing::HasSubstr;

constexpr int kPort = 7400;  // inside the namespaces, so free whatever the machine runs
constexpr const char* kGroup = "239.255.0.1";  // SPDP's multicast group

sockaddr_in Endpoint(const std::string& address, int port) {
  sockaddr_in endpoint{};
  endpoint.sin_family = AF_INET;
  endpoint.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, address.c_str(), &endpoint.sin_addr);
  return endpoint;
}

// A UDP socket in `host` bound to `address`:kPort.
int BoundSocket(const NetnsLan& lan, int host, const std::string& address) {
  const int fd = lan.SocketIn(host, AF_INET, SOCK_DGRAM);
  EXPECT_GE(fd, 0);
  const int yes = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  const sockaddr_in endpoint = Endpoint(address, kPort);
  EXPECT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&endpoint), sizeof endpoint), 0)
      << strerror(errno);
  return fd;
}

void Send(int fd, const std::string& text, const std::string& address) {
  const sockaddr_in to = Endpoint(address, kPort);
  ASSERT_EQ(
      sendto(fd, text.data(), text.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to),
      static_cast<ssize_t>(text.size()))
      << strerror(errno);
}

// The next datagram within `timeout_ms`, or "" when none comes.
std::string Receive(int fd, int timeout_ms) {
  pollfd entry{fd, POLLIN, 0};
  if (poll(&entry, 1, timeout_ms) != 1) return "";
  char buffer[256];
  const ssize_t count = recv(fd, buffer, sizeof buffer, 0);
  return count > 0 ? std::string(buffer, static_cast<size_t>(count)) : "";
}

// A sender in host 0 and a receiver in host 1 that has joined kGroup on its LAN address.
struct MulticastPair {
  explicit MulticastPair(const NetnsLan& lan)
      : sender(lan.SocketIn(0, AF_INET, SOCK_DGRAM)), receiver(BoundSocket(lan, 1, "0.0.0.0")) {
    ip_mreq membership{};
    inet_pton(AF_INET, kGroup, &membership.imr_multiaddr);
    inet_pton(AF_INET, NetnsLan::Address(1).c_str(), &membership.imr_interface);
    EXPECT_EQ(setsockopt(receiver, IPPROTO_IP, IP_ADD_MEMBERSHIP, &membership, sizeof membership),
              0)
        << strerror(errno);
    // As Fast DDS does: the interface named, so that no multicast route is needed.
    in_addr interface {};
    inet_pton(AF_INET, NetnsLan::Address(0).c_str(), &interface);
    EXPECT_EQ(setsockopt(sender, IPPROTO_IP, IP_MULTICAST_IF, &interface, sizeof interface), 0)
        << strerror(errno);
  }
  ~MulticastPair() {
    close(sender);
    close(receiver);
  }
  int sender;
  int receiver;
};

TEST(NetnsLanTest, ADatagramCrossesFromOneHostToAnother) {
  PLEXUS_SKIP_WITHOUT_NETNS();
  NetnsLan lan({.hosts = 3});
  const int receiver = BoundSocket(lan, 2, NetnsLan::Address(2));
  const int sender = lan.SocketIn(0, AF_INET, SOCK_DGRAM);
  Send(sender, "hello from h0", NetnsLan::Address(2));
  EXPECT_EQ(Receive(receiver, 5000), "hello from h0");
  close(sender);
  close(receiver);
}

TEST(NetnsLanTest, EachHostIsANetworkStackOfItsOwn) {
  PLEXUS_SKIP_WITHOUT_NETNS();
  NetnsLan lan({.hosts = 2});
  // Host 1's address does not exist in host 0, nor any LAN address in the test's own namespace.
  const int fd = lan.SocketIn(0, AF_INET, SOCK_DGRAM);
  const sockaddr_in other = Endpoint(NetnsLan::Address(1), kPort);
  EXPECT_NE(bind(fd, reinterpret_cast<const sockaddr*>(&other), sizeof other), 0);
  EXPECT_EQ(errno, EADDRNOTAVAIL);
  close(fd);
  const ProcessResult outside = RunProcess({"/usr/sbin/ip", "-brief", "address"});
  EXPECT_THAT(outside.out, ::testing::Not(HasSubstr("10.200.0.1/24")));
}

TEST(NetnsLanTest, AProgramRunsInsideAHost) {
  PLEXUS_SKIP_WITHOUT_NETNS();
  NetnsLan lan({.hosts = 2});
  const ProcessResult result = RunProcess(lan.In(1, {"/usr/sbin/ip", "-brief", "address"}));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("10.200.0.2/24"));
  EXPECT_THAT(result.out, HasSubstr("lo               UNKNOWN        127.0.0.1/8"));
}

TEST(NetnsLanTest, MulticastCrossesByDefault) {
  PLEXUS_SKIP_WITHOUT_NETNS();
  NetnsLan lan({.hosts = 2});
  MulticastPair pair(lan);
  Send(pair.sender, "to the group", kGroup);
  EXPECT_EQ(Receive(pair.receiver, 5000), "to the group");
}

TEST(NetnsLanTest, MulticastIsDroppedWhenBlockedWhileUnicastStillCrosses) {
  PLEXUS_SKIP_WITHOUT_NETNS({.multicast = false});
  NetnsLan lan({.hosts = 2, .multicast = false});
  MulticastPair pair(lan);
  Send(pair.sender, "to the group", kGroup);
  // The unicast datagram goes the same way after the multicast one: when it has arrived, the
  // multicast one would have too, had the switch forwarded it.
  Send(pair.sender, "to host 1", NetnsLan::Address(1));
  EXPECT_EQ(Receive(pair.receiver, 5000), "to host 1");
  EXPECT_EQ(Receive(pair.receiver, 200), "");
}

TEST(NetnsLanTest, TeardownKillsWhatRunsInsideAndRemovesTheNamespaces) {
  PLEXUS_SKIP_WITHOUT_NETNS();
  std::vector<std::string> names;
  ChildProcess* sleeper = nullptr;
  {
    NetnsLan lan({.hosts = 2});
    names = {lan.Namespace(0), lan.Namespace(1)};
    sleeper = new ChildProcess(lan.In(1, {"/bin/sleep", "600"}));
    for (const std::string& name : names) {
      EXPECT_TRUE(std::filesystem::exists("/run/netns/" + name)) << name;
    }
  }
  for (const std::string& name : names) {
    EXPECT_FALSE(std::filesystem::exists("/run/netns/" + name)) << name;
  }
  const ProcessResult ended = sleeper->Wait(std::chrono::seconds(5));
  EXPECT_EQ(ended.signal, SIGKILL);
  delete sleeper;
}

}  // namespace
}  // namespace plexus::testing
