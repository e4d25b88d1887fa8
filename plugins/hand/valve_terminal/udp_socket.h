// File: hand/valve_terminal/udp_socket.h
//
// A non-blocking IPv4 UDP socket for the valve terminal's two ends: bound to a local address and
// port (0: the kernel picks), datagrams sent to and received from any peer.
#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "plexus/status.h"

namespace plexus::hand::valve {

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket() { Close(); }
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // Binds `address` (dotted IPv4) and `port`; the error names both and the reason.
  Status Open(const std::string& address, std::uint16_t port);
  void Close();
  bool open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  std::uint16_t local_port() const;

  // The peer's address, or an error naming the text that is not one.
  static Status Resolve(const std::string& address, std::uint16_t port, sockaddr_in& out);
  // Whether the whole datagram went out.
  bool SendTo(std::string_view datagram, const sockaddr_in& to) const;
  // Waits up to `timeout_ms` for the socket to be readable (false: nothing came).
  bool Wait(int timeout_ms) const;
  // One datagram into `buffer` (its length; -1 when none is waiting). Datagrams longer than the
  // buffer come cut, with `truncated` set.
  long Receive(char* buffer, std::size_t size, sockaddr_in& from, bool& truncated) const;

 private:
  int fd_ = -1;
};

}  // namespace plexus::hand::valve
