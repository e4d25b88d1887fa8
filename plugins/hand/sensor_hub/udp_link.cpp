#include "hand/sensor_hub/udp_link.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <cstring>

namespace plexus::hand::hub {

Status UdpLink::Start(Settings settings) {
  Stop();
  counters_.Reset();
  name_ = "udp:" + settings.bind + ":" + std::to_string(settings.port);
  sockaddr_in local{};
  if (!net::ParseIpv4Endpoint(settings.bind + ":" + std::to_string(settings.port), local)) {
    return Status::InvalidArgument(name_ + ": " + settings.bind + " is not an IPv4 address");
  }
  has_peer_ = false;
  if (settings.peer) {
    if (!net::ParseIpv4Endpoint(*settings.peer, peer_)) {
      return Status::InvalidArgument(name_ + ": hub=" + *settings.peer +
                                     " is not ADDRESS:PORT (IPv4)");
    }
    has_peer_ = true;
  }
  if (Status opened = socket_.Open(settings.bind, static_cast<std::uint16_t>(settings.port), name_);
      !opened.ok()) {
    return opened;
  }
  local_port_ = socket_.local_port();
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
  stop_fd_ = -1;
  socket_.Close();
  counters_.connected = false;
}

bool UdpLink::SetStale(bool stale) {
  if (counters_.stale.load(std::memory_order_relaxed) == stale) return false;
  counters_.stale = stale;
  if (stale) serial::LinkCounters::Increment(counters_.stale_events);
  return true;
}

bool UdpLink::Send(std::string_view datagram, const char* what, Clock::time_point now) {
  if (has_peer_ && socket_.SendTo(datagram, peer_)) {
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
    pollfd fds[2] = {{stop_fd_, POLLIN, 0}, {socket_.fd(), POLLIN, 0}};
    poll(fds, 2,
         wake == kNever ? 1000
                        : static_cast<int>(std::clamp<std::int64_t>(wait.count() + 1, 0, 1000)));
    if ((fds[0].revents & POLLIN) != 0) {
      protocol_.Stopping(Clock::now());
      return;
    }
    for (;;) {
      sockaddr_in from{};
      std::size_t size = 0;
      const long got = socket_.Receive(buffer, sizeof buffer, from, size);
      if (got < 0) break;
      const Clock::time_point now = Clock::now();
      peer_ = from;  // answer the hub where it speaks from
      has_peer_ = true;
      if (size > sizeof buffer) {
        serial::LinkCounters::Increment(counters_.malformed);
        serial::LinkCounters::Increment(counters_.bytes_discarded, size);
        LogFault(now, "%s: a datagram of %zu bytes, longer than any frame", name_.c_str(), size);
        continue;
      }
      protocol_.Received(std::string_view(buffer, static_cast<std::size_t>(got)), now);
    }
    wake = protocol_.Serve(Clock::now());
  }
}

}  // namespace plexus::hand::hub
