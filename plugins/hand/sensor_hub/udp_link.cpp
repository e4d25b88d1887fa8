#include "hand/sensor_hub/udp_link.h"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdarg>
#include <cstring>

namespace plexus::hand::hub {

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

Status UdpLink::Start(Settings settings) {
  Stop();
  counters_.Reset();
  name_ = "udp:" + settings.bind + ":" + std::to_string(settings.port);
  sockaddr_in local{};
  if (!ParseIpv4Endpoint(settings.bind + ":" + std::to_string(settings.port), local)) {
    return Status::InvalidArgument(name_ + ": " + settings.bind + " is not an IPv4 address");
  }
  has_peer_ = false;
  if (settings.peer) {
    if (!ParseIpv4Endpoint(*settings.peer, peer_)) {
      return Status::InvalidArgument(name_ + ": hub=" + *settings.peer +
                                     " is not ADDRESS:PORT (IPv4)");
    }
    has_peer_ = true;
  }
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0 || bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
    const std::string why = std::strerror(errno);
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
    return Status::Unavailable("cannot bind " + name_ + ": " + why);
  }
  socklen_t length = sizeof local;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &length);
  local_port_ = ntohs(local.sin_port);
  stop_fd_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  counters_.connected = true;
  serial::LinkCounters::Increment(counters_.connects);
  log_.Info("listening on %s", name_.c_str());
  thread_ = std::thread([this] { Loop(); });
  return Status::Ok();
}

void UdpLink::Stop() {
  if (thread_.joinable()) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t written = write(stop_fd_, &one, sizeof one);
    thread_.join();
  }
  if (stop_fd_ >= 0) close(stop_fd_);
  if (fd_ >= 0) close(fd_);
  stop_fd_ = fd_ = -1;
  counters_.connected = false;
}

bool UdpLink::SetStale(bool stale) {
  if (counters_.stale.load(std::memory_order_relaxed) == stale) return false;
  counters_.stale = stale;
  if (stale) serial::LinkCounters::Increment(counters_.stale_events);
  return true;
}

bool UdpLink::Send(std::string_view datagram, const char* what, Clock::time_point now) {
  if (has_peer_ &&
      sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&peer_),
             sizeof peer_) == static_cast<ssize_t>(datagram.size())) {
    serial::LinkCounters::Increment(counters_.frames_sent);
    return true;
  }
  serial::LinkCounters::Increment(counters_.send_failures);
  LogFault(now, "%s: cannot send %s: %s", name_.c_str(), what,
           has_peer_ ? std::strerror(errno) : "the hub has not been heard from yet");
  return false;
}

void UdpLink::LogFault(Clock::time_point now, const char* format, ...) {
  if (const std::uint64_t left_out = fault_log_.Rollover(now); left_out > 0) {
    log_.Warn("%s: %llu more fault lines left out in the last second", name_.c_str(),
              static_cast<unsigned long long>(left_out));
  }
  if (!fault_log_.Admit(now)) return;
  va_list args;
  va_start(args, format);
  log_.Log(LogLevel::kWarn, format, args);
  va_end(args);
}

void UdpLink::Loop() {
  protocol_.Connected(Clock::now());
  char buffer[2048];
  Clock::time_point wake = Clock::now();
  for (;;) {
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(wake - Clock::now());
    pollfd fds[2] = {{stop_fd_, POLLIN, 0}, {fd_, POLLIN, 0}};
    poll(fds, 2,
         wake == kNever ? 1000
                        : static_cast<int>(std::clamp<std::int64_t>(wait.count() + 1, 0, 1000)));
    if ((fds[0].revents & POLLIN) != 0) {
      protocol_.Stopping(Clock::now());
      return;
    }
    for (;;) {
      sockaddr_in from{};
      socklen_t length = sizeof from;
      const ssize_t got = recvfrom(fd_, buffer, sizeof buffer, MSG_TRUNC,
                                   reinterpret_cast<sockaddr*>(&from), &length);
      if (got < 0) break;
      const Clock::time_point now = Clock::now();
      peer_ = from;  // answer the hub where it speaks from
      has_peer_ = true;
      if (static_cast<std::size_t>(got) > sizeof buffer) {
        serial::LinkCounters::Increment(counters_.malformed);
        serial::LinkCounters::Increment(counters_.bytes_discarded, static_cast<std::uint64_t>(got));
        LogFault(now, "%s: a datagram of %zd bytes, longer than any frame", name_.c_str(), got);
        continue;
      }
      protocol_.Received(std::string_view(buffer, static_cast<std::size_t>(got)), now);
    }
    wake = protocol_.Serve(Clock::now());
  }
}

}  // namespace plexus::hand::hub
