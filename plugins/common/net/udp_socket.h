// File: common/net/udp_socket.h
//
// A non-blocking IPv4 UDP socket, as drivers of devices on a network and their simulators use it:
// bound to a local address and port (0: the kernel picks), datagrams sent to and received from
// any peer; and the parsing of "ADDRESS:PORT". No thread: hand/valve_terminal polls it from its
// own, hand/sensor_hub's UdpLink runs a link thread around it.
//
// Example:
//   net::UdpSocket socket;
//   if (Status s = socket.Open("127.0.0.1", 0); !s.ok()) return s;
//   sockaddr_in peer{};
//   net::UdpSocket::Resolve("127.0.0.1", 7777, peer);
//   socket.SendTo("hello", peer);
#pragma once

#include <netinet/in.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "plexus/status.h"

namespace plexus::net {

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket() { Close(); }
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // Binds `address` (dotted IPv4) and `port`. The error names the link as `name` when given (else
  // "UDP ADDRESS:PORT") and the reason.
  Status Open(const std::string& address, std::uint16_t port, std::string_view name = {});
  void Close();
  bool open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  std::uint16_t local_port() const;

  // The peer's address, or an error naming the text that is not one.
  static Status Resolve(const std::string& address, std::uint16_t port, sockaddr_in& out);
  // Whether the whole datagram went out (errno says why not).
  bool SendTo(std::string_view datagram, const sockaddr_in& to) const;
  // Waits up to `timeout_ms` for the socket to be readable (false: nothing came).
  bool Wait(int timeout_ms) const;
  // One datagram into `buffer`: the bytes stored (-1 when none is waiting), with the datagram's
  // whole length in `datagram_size`; a longer datagram than the buffer comes cut to `size`.
  long Receive(char* buffer, std::size_t size, sockaddr_in& from, std::size_t& datagram_size) const;

 private:
  int fd_ = -1;
};

// "ADDRESS:PORT" (dotted IPv4, port 0 ... 65535) into a socket address; false when it is not one.
bool ParseIpv4Endpoint(std::string_view text, sockaddr_in& address);

}  // namespace plexus::net
