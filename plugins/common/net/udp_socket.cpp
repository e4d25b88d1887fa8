// File: common/net/udp_socket.cpp
#include "common/net/udp_socket.h"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

namespace plexus::net {

Status UdpSocket::Resolve(const std::string& address, std::uint16_t port, sockaddr_in& out) {
  out = {};
  out.sin_family = AF_INET;
  out.sin_port = htons(port);
  if (inet_pton(AF_INET, address.c_str(), &out.sin_addr) != 1) {
    return Status::InvalidArgument("\"" + address +
                                   "\" is not an IPv4 address (dotted, as 192.168.4.34)");
  }
  return Status::Ok();
}

Status UdpSocket::Open(const std::string& address, std::uint16_t port, std::string_view name) {
  Close();
  sockaddr_in local{};
  if (Status status = Resolve(address, port, local); !status.ok()) return status;
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return Status::Internal(std::string("socket(): ") + std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int error = errno;
    Close();
    const std::string what =
        name.empty() ? "UDP " + address + ":" + std::to_string(port) : std::string(name);
    return Status::Unavailable("cannot bind " + what + ": " + std::strerror(error));
  }
  return Status::Ok();
}

void UdpSocket::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::uint16_t UdpSocket::local_port() const {
  sockaddr_in local{};
  socklen_t length = sizeof local;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &length) != 0) return 0;
  return ntohs(local.sin_port);
}

bool UdpSocket::SendTo(std::string_view datagram, const sockaddr_in& to) const {
  const ssize_t sent = ::sendto(fd_, datagram.data(), datagram.size(), MSG_NOSIGNAL,
                                reinterpret_cast<const sockaddr*>(&to), sizeof to);
  return sent == static_cast<ssize_t>(datagram.size());
}

bool UdpSocket::Wait(int timeout_ms) const {
  pollfd poll_fd{.fd = fd_, .events = POLLIN, .revents = 0};
  return ::poll(&poll_fd, 1, timeout_ms) > 0 && (poll_fd.revents & POLLIN) != 0;
}

long UdpSocket::Receive(char* buffer, std::size_t size, sockaddr_in& from,
                        std::size_t& datagram_size) const {
  socklen_t length = sizeof from;
  // MSG_TRUNC: the datagram's real length, even when the buffer is shorter.
  const ssize_t got =
      ::recvfrom(fd_, buffer, size, MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &length);
  if (got < 0) return -1;
  datagram_size = static_cast<std::size_t>(got);
  return datagram_size > size ? static_cast<long>(size) : static_cast<long>(got);
}

bool ParseIpv4Endpoint(std::string_view text, sockaddr_in& address) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos) return false;
  const std::string host(text.substr(0, colon));
  const std::string_view port_text = text.substr(colon + 1);
  int port = -1;
  const auto [end, error] =
      std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (error != std::errc() || end != port_text.data() + port_text.size() || port < 0 ||
      port > 65535) {
    return false;
  }
  address = {};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  return inet_pton(AF_INET, host.c_str(), &address.sin_addr) == 1;
}

}  // namespace plexus::net
