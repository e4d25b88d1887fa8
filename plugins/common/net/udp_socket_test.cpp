// File: common/net/udp_socket_test.cpp
#include "common/net/udp_socket.h"

#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cerrno>
#include <string>

namespace plexus::net {
namespace {

using ::testing::HasSubstr;

TEST(UdpSocket, SendsAndReceivesOnLoopbackWithTheSender) {
  UdpSocket a, b;
  ASSERT_TRUE(a.Open("127.0.0.1", 0).ok());
  ASSERT_TRUE(b.Open("127.0.0.1", 0).ok());
  EXPECT_TRUE(a.open());
  EXPECT_NE(a.local_port(), 0);
  sockaddr_in to{};
  ASSERT_TRUE(UdpSocket::Resolve("127.0.0.1", b.local_port(), to).ok());
  char buffer[16];
  sockaddr_in from{};
  std::size_t size = 0;
  EXPECT_EQ(b.Receive(buffer, sizeof buffer, from, size), -1);  // nothing yet, no blocking
  ASSERT_TRUE(a.SendTo("hello", to));
  ASSERT_TRUE(b.Wait(1000));
  ASSERT_EQ(b.Receive(buffer, sizeof buffer, from, size), 5);
  EXPECT_EQ(std::string(buffer, 5), "hello");
  EXPECT_EQ(size, 5u);
  EXPECT_EQ(ntohs(from.sin_port), a.local_port());
  EXPECT_FALSE(b.Wait(0));
}

TEST(UdpSocket, ALongDatagramComesCutWithItsLength) {
  UdpSocket a, b;
  ASSERT_TRUE(a.Open("127.0.0.1", 0).ok());
  ASSERT_TRUE(b.Open("127.0.0.1", 0).ok());
  sockaddr_in to{};
  ASSERT_TRUE(UdpSocket::Resolve("127.0.0.1", b.local_port(), to).ok());
  ASSERT_TRUE(a.SendTo(std::string(40, 'x'), to));
  ASSERT_TRUE(b.Wait(1000));
  char buffer[16];
  sockaddr_in from{};
  std::size_t size = 0;
  EXPECT_EQ(b.Receive(buffer, sizeof buffer, from, size), 16);
  EXPECT_EQ(size, 40u);
}

TEST(UdpSocket, ErrorsNameTheAddressAndTheReason) {
  UdpSocket a, b;
  ASSERT_TRUE(a.Open("127.0.0.1", 0).ok());
  const Status taken = b.Open("127.0.0.1", a.local_port());
  EXPECT_EQ(taken.code(), StatusCode::kUnavailable);
  EXPECT_THAT(taken.message(),
              HasSubstr("cannot bind UDP 127.0.0.1:" + std::to_string(a.local_port()) + ": "));
  EXPECT_FALSE(b.open());
  EXPECT_THAT(b.Open("127.0.0.1", a.local_port(), "udp:lo").message(),
              HasSubstr("cannot bind udp:lo: "));
  EXPECT_THAT(b.Open("localhost", 0).message(),
              HasSubstr("\"localhost\" is not an IPv4 address (dotted, as 192.168.4.34)"));
}

TEST(ParseIpv4Endpoint, TakesAddressColonPortOnly) {
  sockaddr_in address{};
  ASSERT_TRUE(ParseIpv4Endpoint("192.168.1.50:7782", address));
  EXPECT_EQ(ntohs(address.sin_port), 7782);
  EXPECT_EQ(ntohl(address.sin_addr.s_addr), 0xC0A80132u);
  EXPECT_TRUE(ParseIpv4Endpoint("0.0.0.0:0", address));
  for (const char* bad :
       {"192.168.1.50", "localhost:1", "1.2.3.4:65536", "1.2.3.4:-1", "1.2.3.4:12x", "1.2.3.4:"}) {
    EXPECT_FALSE(ParseIpv4Endpoint(bad, address)) << bad;
  }
}

}  // namespace
}  // namespace plexus::net
