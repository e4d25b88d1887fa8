#include "common/serial/serial_link.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <utility>

namespace plexus::serial {

Status SerialLink::Start(Settings settings) {
  settings_ = std::move(settings);
  counters_.Reset();
  next_connect_ = {};
  last_open_error_.clear();
  fault_log_ = FaultLogLimiter();
  stop_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (stop_fd_ < 0) return Status::Internal(std::string("eventfd failed: ") + std::strerror(errno));
  thread_ = std::thread([this] { Loop(); });
  return Status::Ok();
}

void SerialLink::Stop() {
  if (thread_.joinable()) {
    const std::uint64_t one = 1;
    (void)!::write(stop_fd_, &one, sizeof one);
    thread_.join();
  }
  if (stop_fd_ >= 0) ::close(stop_fd_);
  stop_fd_ = -1;
}

bool SerialLink::SetStale(bool stale) {
  if (counters_.stale.load(std::memory_order_relaxed) == stale) return false;
  counters_.stale = stale;
  if (stale) LinkCounters::Increment(counters_.stale_events);
  return true;
}

bool SerialLink::Send(std::string_view bytes, const char* what, Clock::time_point now) {
  const ssize_t written = ::write(port_.fd(), bytes.data(), bytes.size());
  if (written == static_cast<ssize_t>(bytes.size())) {
    LinkCounters::Increment(counters_.frames_sent);
    return true;
  }
  LinkCounters::Increment(counters_.send_failures);
  if (written < 0) {
    LogFault(now, "%s: cannot send a %s: %s", device().c_str(), what, std::strerror(errno));
  } else {
    LogFault(now, "%s: sent %zd of the %zu bytes of a %s", device().c_str(), written, bytes.size(),
             what);
  }
  return false;
}

void SerialLink::LogFault(Clock::time_point now, const char* format, ...) {
  ReportSuppressedFaults(now);
  if (!fault_log_.Admit(now)) return;
  va_list args;
  va_start(args, format);
  log_.Log(LogLevel::kWarn, format, args);
  va_end(args);
}

// ---- The link thread. ----

void SerialLink::Loop() {
  for (;;) {
    const Clock::time_point now = Clock::now();
    ReportSuppressedFaults(now);
    if (!port_.is_open()) {
      if (now < next_connect_) {
        if (WaitForStop(next_connect_ - now)) break;
        continue;
      }
      Connect(now);
      if (!port_.is_open()) continue;
    }
    const Clock::time_point wake = protocol_.Serve(now);
    const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::max(wake - now, Clock::duration::zero()));
    const timespec timeout{.tv_sec = static_cast<time_t>(wait.count() / 1'000'000'000),
                           .tv_nsec = static_cast<long>(wait.count() % 1'000'000'000)};
    pollfd fds[2] = {{.fd = port_.fd(), .events = POLLIN, .revents = 0},
                     {.fd = stop_fd_, .events = POLLIN, .revents = 0}};
    if (::ppoll(fds, 2, &timeout, nullptr) < 0 && errno != EINTR) {
      Disconnect(std::string("poll failed: ") + std::strerror(errno), Clock::now());
      continue;
    }
    if (fds[1].revents != 0) break;
    if (fds[0].revents == 0) continue;
    if (!Receive()) continue;
    if ((fds[0].revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
      Disconnect("the device hung up", Clock::now());
    }
  }
  if (port_.is_open()) {
    protocol_.Stopping(Clock::now());
    port_.Close();
  }
  counters_.connected = false;
}

bool SerialLink::WaitForStop(Clock::duration timeout) {
  pollfd stop{.fd = stop_fd_, .events = POLLIN, .revents = 0};
  const int milliseconds =
      static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(timeout).count());
  return ::poll(&stop, 1, milliseconds) > 0;
}

void SerialLink::Connect(Clock::time_point now) {
  next_connect_ = now + Seconds(settings_.reconnect_interval);
  if (Status opened = port_.Open(settings_.device, settings_.baud); !opened.ok()) {
    // Once per distinct reason, not once per attempt; health.connected says the rest.
    if (opened.message() != last_open_error_) {
      log_.Warn("%s; trying again every %g s", opened.message().c_str(),
                settings_.reconnect_interval);
      last_open_error_ = opened.message();
    }
    return;
  }
  last_open_error_.clear();
  protocol_.Connected(now);
  LinkCounters::Increment(counters_.connects);
  counters_.connected = true;
  log_.Info("connected to %s at %s baud%s", device().c_str(), settings_.baud_name.c_str(),
            settings_.connected_note.c_str());
}

void SerialLink::Disconnect(const std::string& why, Clock::time_point now) {
  protocol_.Lost(now);
  port_.Close();
  LinkCounters::Increment(counters_.disconnects);
  counters_.connected = false;
  SetStale(true);
  log_.Warn("lost %s (%s): %s; trying again every %g s", device().c_str(), why.c_str(),
            settings_.lost_note.c_str(), settings_.reconnect_interval);
}

bool SerialLink::Receive() {
  char buffer[512];
  for (;;) {
    const ssize_t count = ::read(port_.fd(), buffer, sizeof buffer);
    const Clock::time_point now = Clock::now();
    if (count > 0) {
      protocol_.Received({buffer, static_cast<std::size_t>(count)}, now);
      if (static_cast<std::size_t>(count) < sizeof buffer) return true;
    } else if (count == 0) {
      Disconnect("end of file", now);
      return false;
    } else if (errno == EAGAIN || errno == EWOULDBLOCK) {
      return true;
    } else if (errno != EINTR) {
      // EIO is how a tty says its other end (a USB adapter, a PTY's master) went away.
      Disconnect(std::string("read failed: ") + std::strerror(errno), now);
      return false;
    }
  }
}

void SerialLink::ReportSuppressedFaults(Clock::time_point now) {
  if (const std::uint64_t left_out = fault_log_.Rollover(now); left_out > 0) {
    log_.Warn("%llu more faults on %s in the last second were not logged (health counts them all)",
              static_cast<unsigned long long>(left_out), device().c_str());
  }
}

}  // namespace plexus::serial
