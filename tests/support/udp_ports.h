// Free UDP ports on loopback for tests that run peers on real sockets (cannelloni tunnels).
#pragma once

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <utility>

namespace plexus::testing {

// Two UDP ports free on loopback: each bound to port 0 so the kernel picks it, both sockets held
// until both are known, so the two differ. Closed before the caller binds them (a window in
// which another program could take one: then the opener says so and the test fails with it).
inline std::pair<int, int> FreeUdpPorts() {
  int sockets[2];
  int ports[2];
  for (int i = 0; i < 2; ++i) {
    sockets[i] = socket(AF_INET, SOCK_DGRAM, 0);
    EXPECT_GE(sockets[i], 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(bind(sockets[i], reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
    socklen_t length = sizeof(address);
    EXPECT_EQ(getsockname(sockets[i], reinterpret_cast<sockaddr*>(&address), &length), 0);
    ports[i] = ntohs(address.sin_port);
  }
  for (const int fd : sockets) close(fd);
  return {ports[0], ports[1]};
}

}  // namespace plexus::testing
