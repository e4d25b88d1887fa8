#include "pneunet/rig_driver/rig_driver.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstring>

namespace plexus::pneunet {

namespace {

using serial::LinkCounters;

std::chrono::steady_clock::duration Seconds(double seconds) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(seconds));
}

}  // namespace

RigDriver::RigDriver()
    : device_(DeclareString("device",
                            {.default_value = "/dev/ttyACM0",
                             .doc = "the board's serial device (a /dev/serial/by-id/ link survives "
                                    "replugging); need not exist yet"})),
      baud_(DeclareEnum<speed_t>("baud", {.choices = serial::kBaudRates,
                                          .default_value = B115200,
                                          .doc = "serial speed, as the firmware's SERIAL_BAUD"})),
      divider_resistor_(DeclareReal("divider_resistor",
                                    {.default_value = 47000.0,
                                     .min = 1.0,
                                     .unit = "ohm",
                                     .doc = "the fixed resistor from the ADC pin to ground"})),
      divider_supply_(
          DeclareReal("divider_supply", {.default_value = 5.0,
                                         .min = 0.1,
                                         .max = 50.0,
                                         .unit = "V",
                                         .doc = "the voltage across sensor and resistor"})),
      adc_reference_(DeclareReal(
          "adc_reference", {.default_value = 5.0,
                            .min = 0.1,
                            .max = 50.0,
                            .unit = "V",
                            .doc = "the ADC's reference voltage (the Mega's default: its 5 V)"})),
      stale_deadline_(DeclareReal(
          "stale_deadline", {.default_value = 0.2,
                             .min = 0.005,
                             .max = 10.0,
                             .unit = "s",
                             .doc = "without a valid reading for this long the valve is closed "
                                    "(duty 0 sent) until readings return"})),
      reconnect_interval_(DeclareReal(
          "reconnect_interval", {.default_value = 0.5,
                                 .min = 0.01,
                                 .max = 60.0,
                                 .unit = "s",
                                 .doc = "how often to try opening the device while it is away"})),
      command_rate_(DeclareReal("command_rate",
                                {.default_value = 30.0,
                                 .min = 1.0,
                                 .max = 1000.0,
                                 .unit = "Hz",
                                 .doc = "duty commands sent per second (30: one per PWM period)"})),
      duty_(DeclareInput<msg::Scalar>(
          "duty", {.doc = "valve duty cycle, percent (0 to 100, clamped); 0 until the first sample",
                   .required = false,
                   .direct_feedthrough = false})),
      resistance_(DeclareOutput<msg::Scalar>(
          "resistance", {.doc = "flex sensor resistance, ohm, one sample per board reading"})),
      applied_duty_(DeclareOutput<msg::Scalar>(
          "applied_duty", {.doc = "the duty the board reports it applies, percent (0 after the "
                                  "driver's or the board's safety stop)"})),
      health_(DeclareOutput<msg::LinkHealth>(
          "health", {.doc = "link state and fault counters, every step"})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

RigDriver::~RigDriver() { StopLink(); }

Status RigDriver::CheckParameters() const {
  if (device_.empty()) return Status::Error("device is empty: name the board's serial device");
  return Status::Ok();
}

Status RigDriver::Configure(const ConfigureContext& context) {
  if (context.simulated) {
    return Status::Error(
        "talks to the real rig, which a lockstep (--sim) run cannot wait for; "
        "simulate the rig with pneunet/Actuator instead");
  }
  divider_ = rig::Divider{
      .resistor = divider_resistor_, .supply = divider_supply_, .reference = adc_reference_};
  // The device is not opened here: a rig is often started before the board is plugged in, and
  // the link thread connects whenever it appears (README.md).
  return Status::Ok();
}

Status RigDriver::Activate() {
  counters_.Reset();
  commanded_permille_ = 0;
  steps_ = 0;
  readings_head_ = 0;
  readings_tail_ = 0;
  readings_overflowed_ = 0;
  stop_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (stop_fd_ < 0) return Status::Error(std::string("eventfd failed: ") + std::strerror(errno));
  link_thread_ = std::thread([this] { LinkLoop(); });
  return Status::Ok();
}

StepResult RigDriver::Step(const StepContext& context) {
  step_period_ns_.store(context.period_ns, std::memory_order_relaxed);
  steps_.store(steps_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  if (duty_.HasValue()) {
    const double percent = duty_.Latest().value();
    if (!std::isfinite(percent)) {
      commanded_permille_.store(0, std::memory_order_relaxed);
      log().Error("duty command is not finite (%g): valve closed", percent);
      return StepResult::kError;
    }
    commanded_permille_.store(static_cast<std::uint32_t>(std::lround(
                                  std::clamp(percent, 0.0, 100.0) * rig::kDutyFullScale / 100.0)),
                              std::memory_order_relaxed);
  }

  std::uint64_t head = readings_head_.load(std::memory_order_relaxed);
  const std::uint64_t tail = readings_tail_.load(std::memory_order_acquire);
  msg::Scalar sample;
  for (; head != tail; ++head) {
    const rig::Reading& reading = readings_[head % kReadingQueueSize];
    sample.value(rig::AdcToOhms(reading.adc, divider_));
    resistance_.Write(sample);
    sample.value(reading.duty_permille * 100.0 / rig::kDutyFullScale);
    applied_duty_.Write(sample);
  }
  readings_head_.store(head, std::memory_order_release);

  msg::LinkHealth health;
  counters_.CopyTo(health);
  health_.Write(health);
  return StepResult::kOk;
}

void RigDriver::Deactivate() { StopLink(); }

void RigDriver::StopLink() {
  if (link_thread_.joinable()) {
    const std::uint64_t one = 1;
    (void)!::write(stop_fd_, &one, sizeof one);
    link_thread_.join();
  }
  if (stop_fd_ >= 0) ::close(stop_fd_);
  stop_fd_ = -1;
}

// ---- The link thread. ----

void RigDriver::LinkLoop() {
  Link link;
  const Clock::duration command_period = Seconds(1.0 / command_rate_);
  for (;;) {
    Clock::time_point now = Clock::now();
    ReportSuppressedFaults(link, now);
    if (!link.port.is_open()) {
      if (now < link.next_connect) {
        if (WaitForStop(link.next_connect - now)) break;
        continue;
      }
      Connect(link, now);
      if (!link.port.is_open()) continue;
    }
    CheckFreshness(link, now);
    CheckStepping(link, now);
    if (now >= link.next_command) {
      SendDuty(link, DutyToSend(link), now);
      link.next_command += command_period;
      if (link.next_command <= now) link.next_command = now + command_period;  // fell behind
    }
    Clock::time_point wake = link.next_command;
    if (!counters_.stale.load(std::memory_order_relaxed)) wake = std::min(wake, link.fresh_until);
    if (link.steps_seen > 0 && !link.step_stalled) wake = std::min(wake, link.stepping_until);
    const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::max(wake - now, Clock::duration::zero()));
    const timespec timeout{.tv_sec = static_cast<time_t>(wait.count() / 1'000'000'000),
                           .tv_nsec = static_cast<long>(wait.count() % 1'000'000'000)};
    pollfd fds[2] = {{.fd = link.port.fd(), .events = POLLIN, .revents = 0},
                     {.fd = stop_fd_, .events = POLLIN, .revents = 0}};
    if (::ppoll(fds, 2, &timeout, nullptr) < 0 && errno != EINTR) {
      Disconnect(link, std::string("poll failed: ") + std::strerror(errno), Clock::now());
      continue;
    }
    if (fds[1].revents != 0) break;
    if (fds[0].revents == 0) continue;
    if (!Receive(link)) continue;
    if ((fds[0].revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
      Disconnect(link, "the device hung up", Clock::now());
    }
  }
  // Stopping: close the valve before letting go of the board.
  if (link.port.is_open()) {
    SendDuty(link, 0, Clock::now());
    link.port.Close();
  }
  counters_.connected = false;
}

bool RigDriver::WaitForStop(Clock::duration timeout) {
  pollfd stop{.fd = stop_fd_, .events = POLLIN, .revents = 0};
  const int milliseconds =
      static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(timeout).count());
  return ::poll(&stop, 1, milliseconds) > 0;
}

void RigDriver::Connect(Link& link, Clock::time_point now) {
  link.next_connect = now + Seconds(reconnect_interval_);
  if (Status opened = link.port.Open(device_, baud_); !opened.ok()) {
    // Once per distinct reason, not once per attempt; health.connected says the rest.
    if (opened.message() != link.last_open_error) {
      log().Warn("%s; trying again every %g s", opened.message().c_str(), reconnect_interval_);
      link.last_open_error = opened.message();
    }
    return;
  }
  link.last_open_error.clear();
  link.frame_seen = false;
  link.reading_seen = false;
  link.silence_reported = false;
  link.connected_at = now;
  link.sequence.Restart();
  link.next_command = now;  // duty 0 right away: nothing is fresh yet
  LinkCounters::Increment(counters_.connects);
  counters_.connected = true;
  log().Info("connected to %s at %s baud", device_.c_str(), ChoiceName(baud_).c_str());
}

void RigDriver::Disconnect(Link& link, const std::string& why, Clock::time_point now) {
  link.events.clear();
  link.framer.Restart(link.events);
  for (const rig::StreamEvent& event : link.events) Handle(link, event, now);
  link.port.Close();
  LinkCounters::Increment(counters_.disconnects);
  counters_.connected = false;
  log().Warn("lost %s (%s): the board's watchdog closes the valve; trying again every %g s",
             device_.c_str(), why.c_str(), reconnect_interval_);
  SetStale(link, true, now);
}

bool RigDriver::Receive(Link& link) {
  char buffer[512];
  for (;;) {
    const ssize_t count = ::read(link.port.fd(), buffer, sizeof buffer);
    const Clock::time_point now = Clock::now();
    if (count > 0) {
      link.events.clear();
      link.framer.Feed({buffer, static_cast<std::size_t>(count)}, link.events);
      for (const rig::StreamEvent& event : link.events) Handle(link, event, now);
      if (static_cast<std::size_t>(count) < sizeof buffer) return true;
    } else if (count == 0) {
      Disconnect(link, "end of file", now);
      return false;
    } else if (errno == EAGAIN || errno == EWOULDBLOCK) {
      return true;
    } else if (errno != EINTR) {
      // EIO is how a tty says its other end (a USB adapter, a PTY's master) went away.
      Disconnect(link, std::string("read failed: ") + std::strerror(errno), now);
      return false;
    }
  }
}

void RigDriver::Handle(Link& link, const rig::StreamEvent& event, Clock::time_point now) {
  if (const auto* fault = std::get_if<rig::StreamFault>(&event)) {
    switch (fault->kind) {
      case rig::FaultKind::kGarbage:
        break;  // counted in bytes only
      case rig::FaultKind::kTruncated:
        LinkCounters::Increment(counters_.truncated);
        break;
      case rig::FaultKind::kBadChecksum:
        LinkCounters::Increment(counters_.bad_checksum);
        break;
      case rig::FaultKind::kMalformed:
        LinkCounters::Increment(counters_.malformed);
        break;
    }
    LinkCounters::Increment(counters_.bytes_discarded, fault->bytes);
    LogFault(link, now, "%s %s", device_.c_str(), fault->message.c_str());
    return;
  }
  const rig::ReceivedFrame& received = std::get<rig::ReceivedFrame>(event);
  LinkCounters::Increment(counters_.frames_ok);
  if (const auto* reading = std::get_if<rig::Reading>(&received.frame)) {
    HandleReading(link, *reading, received.offset, now);
  } else if (const auto* hello = std::get_if<rig::Hello>(&received.frame)) {
    if (link.frame_seen) {
      LinkCounters::Increment(counters_.device_resets);
      LogFault(link, now, "%s byte %llu: the board reset (reset cause 0x%02X)", device_.c_str(),
               static_cast<unsigned long long>(received.offset), hello->reset_cause);
    } else {
      log().Info("board on %s started: protocol %u, reset cause 0x%02X", device_.c_str(),
                 hello->firmware, hello->reset_cause);
    }
    link.wrong_protocol = hello->firmware != rig::kProtocolVersion;
    if (link.wrong_protocol) {
      log().Error(
          "the board on %s speaks protocol %u, this driver %u: its readings are ignored "
          "and the valve stays closed; flash plugins/pneunet/rig_driver/firmware/"
          "pneunet_rig",
          device_.c_str(), hello->firmware, rig::kProtocolVersion);
    }
    link.sequence.Restart();
  }
  link.frame_seen = true;
}

void RigDriver::HandleReading(Link& link, const rig::Reading& reading, std::uint64_t offset,
                              Clock::time_point now) {
  if (link.wrong_protocol) return;
  const auto at = static_cast<unsigned long long>(offset);
  using Verdict = rig::SequenceTracker::Verdict;
  const rig::SequenceTracker::Result order = link.sequence.Observe(reading.seq);
  switch (order.verdict) {
    case Verdict::kFirst:
    case Verdict::kNext:
      break;
    case Verdict::kSkipped:
      LinkCounters::Increment(counters_.sequence_gaps);
      LinkCounters::Increment(counters_.frames_missed, order.missed);
      LogFault(link, now, "%s byte %llu: reading %u follows reading %u (%u missing)",
               device_.c_str(), at, reading.seq, order.previous, order.missed);
      break;
    case Verdict::kRestarted:
      LinkCounters::Increment(counters_.device_resets);
      LogFault(link, now,
               "%s byte %llu: reading 0 follows reading %u without a hello: the board "
               "reset",
               device_.c_str(), at, order.previous);
      break;
    case Verdict::kBackwards:
      LinkCounters::Increment(counters_.sequence_gaps);
      LogFault(link, now, "%s byte %llu: reading %u follows reading %u", device_.c_str(), at,
               reading.seq, order.previous);
      break;
    case Verdict::kRepeated:
      // Old data: neither published nor fresh, so a board stuck repeating itself closes the valve.
      LinkCounters::Increment(counters_.sequence_gaps);
      LogFault(link, now, "%s byte %llu: reading %u repeated; ignored as old data", device_.c_str(),
               at, reading.seq);
      return;
  }
  const std::uint64_t tail = readings_tail_.load(std::memory_order_relaxed);
  if (tail - readings_head_.load(std::memory_order_acquire) < kReadingQueueSize) {
    readings_[tail % kReadingQueueSize] = reading;
    readings_tail_.store(tail + 1, std::memory_order_release);
  } else if (readings_overflowed_.fetch_add(1, std::memory_order_relaxed) == 0) {
    log().Error(
        "readings queue full: the component has not stepped for %zu readings; dropping "
        "new ones",
        kReadingQueueSize);
  }
  link.reading_seen = true;
  link.fresh_until = now + Seconds(stale_deadline_);
  SetStale(link, false, now);
}

std::uint32_t RigDriver::DutyToSend(const Link& link) const {
  if (counters_.stale.load(std::memory_order_relaxed) || link.step_stalled) return 0;
  return commanded_permille_.load(std::memory_order_relaxed);
}

void RigDriver::SendDuty(Link& link, std::uint32_t permille, Clock::time_point now) {
  const std::string line =
      rig::Encode(rig::DutyCommand{.seq = link.command_seq++, .duty_permille = permille});
  const ssize_t written = ::write(link.port.fd(), line.data(), line.size());
  if (written == static_cast<ssize_t>(line.size())) {
    LinkCounters::Increment(counters_.frames_sent);
    return;
  }
  LinkCounters::Increment(counters_.send_failures);
  if (written < 0) {
    LogFault(link, now, "%s: cannot send a duty command: %s", device_.c_str(),
             std::strerror(errno));
  } else {
    LogFault(link, now, "%s: sent %zd of the %zu bytes of a duty command", device_.c_str(), written,
             line.size());
  }
}

void RigDriver::CheckFreshness(Link& link, Clock::time_point now) {
  if (!link.reading_seen && !link.silence_reported &&
      now - link.connected_at >= Seconds(stale_deadline_)) {
    // A board that never speaks: no firmware, another program on it, or another baud rate.
    log().Warn(
        "no reading from %s since connecting %g s ago (is pneunet_rig flashed, at %s "
        "baud?); the valve stays closed",
        device_.c_str(), stale_deadline_, ChoiceName(baud_).c_str());
    link.silence_reported = true;
  }
  if (counters_.stale.load(std::memory_order_relaxed) || now < link.fresh_until) return;
  log().Warn("no valid reading from %s for %g s: valve closed (duty 0) until readings return",
             device_.c_str(), stale_deadline_);
  SetStale(link, true, now);
}

void RigDriver::CheckStepping(Link& link, Clock::time_point now) {
  const std::uint64_t steps = steps_.load(std::memory_order_acquire);
  if (steps != link.steps_seen) {
    link.steps_seen = steps;
    // The next step is due a period later; the deadline applies on top of that.
    link.stepping_until = now + Seconds(stale_deadline_) +
                          std::chrono::nanoseconds(step_period_ns_.load(std::memory_order_relaxed));
    if (link.step_stalled) {
      log().Info("stepping again: the valve follows the duty input");
      link.step_stalled = false;
    }
    return;
  }
  if (steps == 0 || link.step_stalled || now < link.stepping_until) return;
  log().Warn("not stepped for %g s past its period: valve closed (duty 0) until it steps again",
             stale_deadline_);
  link.step_stalled = true;
  if (link.port.is_open()) SendDuty(link, 0, now);
}

void RigDriver::SetStale(Link& link, bool stale, Clock::time_point now) {
  if (counters_.stale.load(std::memory_order_relaxed) == stale) return;
  counters_.stale = stale;
  if (!stale) {
    log().Info("readings from %s are fresh: the valve follows the duty input", device_.c_str());
    return;
  }
  LinkCounters::Increment(counters_.stale_events);
  if (link.port.is_open()) SendDuty(link, 0, now);  // now, not at the next command
}

void RigDriver::LogFault(Link& link, Clock::time_point now, const char* format, ...) {
  ReportSuppressedFaults(link, now);
  if (!link.fault_log.Admit(now)) return;
  va_list args;
  va_start(args, format);
  log().Log(LogLevel::kWarn, format, args);
  va_end(args);
}

void RigDriver::ReportSuppressedFaults(Link& link, Clock::time_point now) {
  if (const std::uint64_t left_out = link.fault_log.Rollover(now); left_out > 0) {
    log().Warn("%llu more faults on %s in the last second were not logged (health counts them all)",
               static_cast<unsigned long long>(left_out), device_.c_str());
  }
}

}  // namespace plexus::pneunet
