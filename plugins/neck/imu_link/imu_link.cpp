#include "neck/imu_link/imu_link.h"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstring>

namespace plexus::neck {

namespace {

using serial::LinkCounters;

std::chrono::steady_clock::duration Seconds(double seconds) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(seconds));
}

std::int64_t Nanoseconds(std::chrono::steady_clock::time_point time) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch()).count();
}

msg::Axes3 ToAxes(const std::array<double, 3>& v) {
  msg::Axes3 axes;
  axes.x(v[0]);
  axes.y(v[1]);
  axes.z(v[2]);
  return axes;
}

}  // namespace

ImuLink::ImuLink()
    : device_(
          DeclareString("device", {.default_value = "/dev/ttyACM0",
                                   .doc = "the Arduino's serial device (a /dev/serial/by-id/ link "
                                          "survives replugging); need not exist yet"})),
      baud_(DeclareEnum<speed_t>(
          "baud", {.choices = serial::kBaudRates,
                   .default_value = B115200,
                   .doc = "serial speed, as the sketch's SERIAL_BAUD (the paper's host: 9600; "
                          "binary streaming needs 115200 or more)"})),
      mode_(DeclareEnum<Mode>(
          "mode", {.choices = {{"legacy", Mode::kLegacy}, {"binary", Mode::kBinary}},
                   .default_value = Mode::kBinary,
                   .doc = "legacy: poll the paper's 'i' request for inclination and "
                          "orientation; binary: switch the board to the raw 9-axis stream"})),
      poll_rate_(DeclareReal("poll_rate", {.default_value = 40.0,
                                           .min = 0.1,
                                           .max = 500.0,
                                           .unit = "Hz",
                                           .doc = "legacy: requests per second (40: the paper's "
                                                  "IMU loop, Ts = 25 ms)"})),
      usb_latency_(DeclareReal(
          "usb_latency", {.default_value = 0.01,
                          .min = 0.0,
                          .max = 1.0,
                          .unit = "s",
                          .doc = "legacy: added to the lab's reply timeout 1.2 * 8 * 20 / baud "
                                 "for the USB round trip"})),
      stream_rate_(DeclareReal(
          "stream_rate", {.default_value = 200.0,
                          .min = 1.0,
                          .max = 200.0,
                          .unit = "Hz",
                          .doc = "binary: samples per second asked of the board (it rounds to "
                                 "200 Hz / N)"})),
      mag_axes_(DeclareEnum<imu::MagAxes>(
          "mag_axes", {.choices = {{"body_frame", imu::MagAxes::kBodyFrame},
                                   {"sparkfun_legacy", imu::MagAxes::kSparkfunLegacy}},
                       .default_value = imu::MagAxes::kBodyFrame,
                       .doc = "binary: the AK8963's axes into the accelerometer's as (my, mx, "
                              "-mz) (body_frame, the datasheet's) or (my, mx, mz) (the SparkFun "
                              "example's and the lab's)"})),
      banner_timeout_(DeclareReal(
          "banner_timeout", {.default_value = 10.0,
                             .min = 0.0,
                             .max = 120.0,
                             .unit = "s",
                             .doc = "how long to wait after connecting for the banner (the board "
                                    "resets and calibrates, about 6 s) before talking anyway"})),
      stale_deadline_(DeclareReal("stale_deadline",
                                  {.default_value = 0.1,
                                   .min = 0.005,
                                   .max = 10.0,
                                   .unit = "s",
                                   .doc = "without valid data for this long the outputs are stale: "
                                          "nothing is written and health.stale is set"})),
      reconnect_interval_(DeclareReal(
          "reconnect_interval",
          {.default_value = 0.5,
           .min = 0.01,
           .max = 60.0,
           .unit = "s",
           .doc = "how often to try opening the device while it is away, and to repeat an "
                  "unanswered HELLO"})),
      imu_(DeclareOutput<msg::ImuSample>(
          "imu", {.doc = "binary: raw samples in SI units, MPU-9250 accelerometer/gyroscope frame, "
                         "stamped when the board took them; one per sample"})),
      inclination_(DeclareOutput<msg::Scalar>(
          "inclination", {.doc = "legacy: the board's inclination, deg; one per reply"})),
      orientation_(DeclareOutput<msg::Scalar>(
          "orientation", {.doc = "legacy: the board's orientation, deg in [0, 360); one per "
                                 "reply"})),
      health_(DeclareOutput<msg::LinkHealth>(
          "health", {.doc = "link state and fault counters, every step"})) {
  SetPeriodicTrigger(kDefaultRateHz);
}

ImuLink::~ImuLink() { StopLink(); }

Status ImuLink::CheckParameters() const {
  if (device_.empty()) {
    return Status::InvalidArgument("parameter device is empty: name the board's serial device");
  }
  return Status::Ok();
}

Status ImuLink::Configure(const ConfigureContext& context) {
  if (context.simulated) {
    return Status::FailedPrecondition(
        "talks to the neck's Arduino, which a lockstep (--sim) run cannot wait for; run "
        "neck_imu_sim for a board on a pseudo-terminal and the graph on the wall clock");
  }
  const double baud = std::stod(ChoiceName(baud_));
  // The lab's host (SerialArduino.cpp): 20 bytes of 8 bits with 20 % margin.
  reply_timeout_ = Seconds(1.2 * 8.0 * 20.0 / baud + usb_latency_);
  // A frame or line stops in the middle when the link is quiet for 10 ms plus 10 character times
  // (a USB serial adapter delivers in bursts; a frame never pauses this long inside).
  quiet_gap_ = Seconds(0.01 + 10.0 * 10.0 / baud);
  return Status::Ok();
}

Status ImuLink::Activate() {
  counters_.Reset();
  queue_head_ = 0;
  queue_tail_ = 0;
  queue_overflowed_ = 0;
  stop_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (stop_fd_ < 0) return Status::Internal(std::string("eventfd failed: ") + std::strerror(errno));
  link_thread_ = std::thread([this] { LinkLoop(); });
  return Status::Ok();
}

StepResult ImuLink::Step(const StepContext& context) {
  // Host stamps (steady clock) into graph time: the graph's now is the steady clock's now.
  const std::int64_t steady_now = Nanoseconds(Clock::now());
  std::uint64_t head = queue_head_.load(std::memory_order_relaxed);
  const std::uint64_t tail = queue_tail_.load(std::memory_order_acquire);
  for (; head != tail; ++head) {
    const Reading& reading = queue_[head % kQueueSize];
    const std::int64_t stamp =
        std::max<std::int64_t>(context.now_ns - (steady_now - reading.host_ns), 1);
    if (reading.legacy) {
      msg::Scalar value;
      value.header().stamp_ns(static_cast<std::uint64_t>(stamp));
      value.value(reading.angles.inclination);
      inclination_.Write(value);
      value.value(reading.angles.orientation);
      orientation_.Write(value);
      continue;
    }
    msg::ImuSample sample;
    sample.header().stamp_ns(static_cast<std::uint64_t>(stamp));
    sample.specific_force(ToAxes(reading.sample.specific_force));
    sample.angular_velocity(ToAxes(reading.sample.angular_velocity));
    sample.magnetic_field(ToAxes(reading.sample.magnetic_field));
    sample.magnetic_field_new(reading.sample.magnetic_field_new);
    // The MPU-9250 has no calibration status.
    sample.calibration().gyroscope(255);
    sample.calibration().accelerometer(255);
    sample.calibration().magnetometer(255);
    sample.calibration().system(255);
    imu_.Write(sample);
  }
  queue_head_.store(head, std::memory_order_release);

  msg::LinkHealth health;
  counters_.CopyTo(health);
  health_.Write(health);
  return StepResult::kOk;
}

void ImuLink::Deactivate() { StopLink(); }

void ImuLink::StopLink() {
  if (link_thread_.joinable()) {
    const std::uint64_t one = 1;
    (void)!::write(stop_fd_, &one, sizeof one);
    link_thread_.join();
  }
  if (stop_fd_ >= 0) ::close(stop_fd_);
  stop_fd_ = -1;
}

// ---- The link thread. ----

void ImuLink::LinkLoop() {
  Link link;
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
    if (link.receiver.pending() && now - link.last_byte >= quiet_gap_) {
      link.events.clear();
      link.receiver.Gap(link.events);
      for (const imu::StreamEvent& event : link.events) Handle(link, event, now);
    }
    Clock::time_point wake = Talk(link, now);
    if (!counters_.stale.load(std::memory_order_relaxed)) wake = std::min(wake, link.fresh_until);
    if (link.receiver.pending()) wake = std::min(wake, link.last_byte + quiet_gap_);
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
  // Stopping: a board left streaming would talk to the next program that opens it; send it back
  // to its boot mode.
  if (link.port.is_open() && link.info_seen) {
    Send(link, imu::Encode(imu::Frame{.seq = link.tx_seq++, .message = imu::Legacy{}}), "LEGACY",
         Clock::now());
  }
  link.port.Close();
  counters_.connected = false;
}

bool ImuLink::WaitForStop(Clock::duration timeout) {
  pollfd stop{.fd = stop_fd_, .events = POLLIN, .revents = 0};
  const int milliseconds =
      static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(timeout).count());
  return ::poll(&stop, 1, milliseconds) > 0;
}

void ImuLink::Connect(Link& link, Clock::time_point now) {
  link.next_connect = now + Seconds(reconnect_interval_);
  if (Status opened = link.port.Open(device_, baud_); !opened.ok()) {
    if (opened.message() != link.last_open_error) {
      log().Warn("%s; trying again every %g s", opened.message().c_str(), reconnect_interval_);
      link.last_open_error = opened.message();
    }
    return;
  }
  link.last_open_error.clear();
  link.connected_at = now;
  link.last_byte = now;
  link.banner_seen = false;
  link.banner_wait_over = banner_timeout_ == 0.0;
  link.data_seen = false;
  link.info_seen = false;
  link.request_outstanding = false;
  link.next_poll = now;
  link.next_hello = now;
  link.sequence.Restart();
  link.device_clock.Restart();
  LinkCounters::Increment(counters_.connects);
  counters_.connected = true;
  log().Info("connected to %s at %s baud; waiting up to %g s for the board's banner",
             device_.c_str(), ChoiceName(baud_).c_str(), banner_timeout_);
}

void ImuLink::Disconnect(Link& link, const std::string& why, Clock::time_point now) {
  link.events.clear();
  link.receiver.Restart(link.events);
  for (const imu::StreamEvent& event : link.events) Handle(link, event, now);
  link.port.Close();
  LinkCounters::Increment(counters_.disconnects);
  counters_.connected = false;
  if (!counters_.stale.load(std::memory_order_relaxed)) {
    counters_.stale = true;
    LinkCounters::Increment(counters_.stale_events);
  }
  log().Warn("lost %s (%s): outputs stale; trying again every %g s", device_.c_str(), why.c_str(),
             reconnect_interval_);
}

bool ImuLink::Receive(Link& link) {
  char buffer[512];
  for (;;) {
    const ssize_t count = ::read(link.port.fd(), buffer, sizeof buffer);
    const Clock::time_point now = Clock::now();
    if (count > 0) {
      link.last_byte = now;
      link.events.clear();
      link.receiver.Feed({buffer, static_cast<std::size_t>(count)}, link.events);
      for (const imu::StreamEvent& event : link.events) Handle(link, event, now);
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

void ImuLink::Handle(Link& link, const imu::StreamEvent& event, Clock::time_point now) {
  if (const auto* fault = std::get_if<imu::StreamFault>(&event)) {
    switch (fault->kind) {
      case imu::FaultKind::kGarbage:
        break;  // counted in bytes only
      case imu::FaultKind::kTruncated:
        LinkCounters::Increment(counters_.truncated);
        break;
      case imu::FaultKind::kBadChecksum:
        LinkCounters::Increment(counters_.bad_checksum);
        break;
      case imu::FaultKind::kMalformed:
        LinkCounters::Increment(counters_.malformed);
        break;
    }
    LinkCounters::Increment(counters_.bytes_discarded, fault->bytes);
    LogFault(link, now, "%s %s", device_.c_str(), fault->message.c_str());
    return;
  }
  LinkCounters::Increment(counters_.frames_ok);
  if (const auto* banner = std::get_if<imu::ReceivedBanner>(&event)) {
    HandleBanner(link, banner->offset, now);
  } else if (const auto* reply = std::get_if<imu::ReceivedReading>(&event)) {
    // A reply in binary mode is the last of the legacy ones, answered before the switch.
    if (mode_ != Mode::kLegacy) return;
    link.request_outstanding = false;
    Publish(link, Reading{.legacy = true, .angles = reply->reading, .host_ns = Nanoseconds(now)},
            now);
  } else if (const auto* frame = std::get_if<imu::ReceivedFrame>(&event)) {
    HandleFrame(link, *frame, now);
  }
}

void ImuLink::HandleBanner(Link& link, std::uint64_t offset, Clock::time_point now) {
  if (link.banner_seen || link.data_seen) {
    LinkCounters::Increment(counters_.device_resets);
    LogFault(link, now, "%s byte %llu: the board reset (its banner again)", device_.c_str(),
             static_cast<unsigned long long>(offset));
  } else {
    log().Info("board on %s calibrated (banner after %.1f s)", device_.c_str(),
               std::chrono::duration<double>(now - link.connected_at).count());
  }
  link.banner_seen = true;
  link.banner_wait_over = true;
  // The board is in legacy mode again, with its counters restarted.
  link.request_outstanding = false;
  link.info_seen = false;
  link.next_poll = now;
  link.next_hello = now;
  link.sequence.Restart();
  link.device_clock.Restart();
}

void ImuLink::HandleFrame(Link& link, const imu::ReceivedFrame& received, Clock::time_point now) {
  const auto at = static_cast<unsigned long long>(received.offset);
  if (const auto* info = std::get_if<imu::Info>(&received.frame.message)) {
    if (!link.info_seen) {
      log().Info(
          "board on %s: firmware %u, MPU-9250 WHO_AM_I 0x%02X, AK8963 WIA 0x%02X, streaming at "
          "%u Hz",
          device_.c_str(), info->firmware, info->mpu_who_am_i, info->mag_who_am_i,
          info->stream_rate_hz);
    }
    if (info->mpu_who_am_i != 0x71 || info->mag_who_am_i != 0x48) {
      log().Warn(
          "the sensor on %s answers WHO_AM_I 0x%02X and WIA 0x%02X where an MPU-9250 answers "
          "0x71 and 0x48: its units may not be this driver's",
          device_.c_str(), info->mpu_who_am_i, info->mag_who_am_i);
    }
    link.info_seen = true;
    link.banner_wait_over = true;
    link.mag_asa = info->mag_asa;
    link.sequence.Restart();
    link.sequence.Observe(received.frame.seq);
    link.device_clock.Restart();
    return;
  }
  const auto* sample = std::get_if<imu::Sample>(&received.frame.message);
  if (sample == nullptr) return;  // the receiver passes the host nothing else
  if (mode_ != Mode::kBinary) return;
  if (!link.info_seen) {
    // A board still streaming for an earlier host: its magnetometer adjustment comes with INFO.
    link.next_hello = std::min(link.next_hello, now);
    return;
  }
  using Verdict = serial::SequenceTracker<std::uint16_t>::Verdict;
  const auto order = link.sequence.Observe(received.frame.seq);
  switch (order.verdict) {
    case Verdict::kFirst:
    case Verdict::kNext:
      break;
    case Verdict::kSkipped:
      LinkCounters::Increment(counters_.sequence_gaps);
      LinkCounters::Increment(counters_.frames_missed, order.missed);
      LogFault(link, now, "%s byte %llu: sample %u follows sample %u (%u missing)", device_.c_str(),
               at, received.frame.seq, order.previous, order.missed);
      break;
    case Verdict::kRestarted:
      LinkCounters::Increment(counters_.device_resets);
      link.device_clock.Restart();
      LogFault(link, now, "%s byte %llu: sample 0 follows sample %u: the board restarted",
               device_.c_str(), at, order.previous);
      break;
    case Verdict::kBackwards:
      LinkCounters::Increment(counters_.sequence_gaps);
      LogFault(link, now, "%s byte %llu: sample %u follows sample %u", device_.c_str(), at,
               received.frame.seq, order.previous);
      break;
    case Verdict::kRepeated:
      LinkCounters::Increment(counters_.sequence_gaps);
      LogFault(link, now, "%s byte %llu: sample %u repeated; ignored as old data", device_.c_str(),
               at, received.frame.seq);
      return;
  }
  const std::int64_t taken = link.device_clock.ToHost(received.frame.device_us, Nanoseconds(now));
  Publish(link, Reading{.sample = imu::ToSi(*sample, link.mag_asa, mag_axes_), .host_ns = taken},
          now);
}

ImuLink::Clock::time_point ImuLink::Talk(Link& link, Clock::time_point now) {
  constexpr Clock::time_point kNever = Clock::time_point::max();
  if (!link.banner_wait_over) {
    const Clock::time_point banner_due = link.connected_at + Seconds(banner_timeout_);
    if (now < banner_due) return banner_due;
    link.banner_wait_over = true;
    log().Warn(
        "no banner from %s within %g s of connecting (a board that did not reset when opened, "
        "or not running neck_imu at %s baud?): talking to it anyway",
        device_.c_str(), banner_timeout_, ChoiceName(baud_).c_str());
  }
  if (mode_ == Mode::kLegacy) {
    if (link.request_outstanding && now >= link.reply_due) {
      link.request_outstanding = false;
      LinkCounters::Increment(counters_.frames_missed);
      LogFault(link, now, "%s: no reply to 'i' within %.1f ms", device_.c_str(),
               std::chrono::duration<double, std::milli>(reply_timeout_).count());
    }
    if (!link.request_outstanding && now >= link.next_poll) {
      Send(link, "i", "request", now);
      link.request_outstanding = true;
      link.reply_due = now + reply_timeout_;
      const Clock::duration period = Seconds(1.0 / poll_rate_);
      link.next_poll += period;
      if (link.next_poll <= now) link.next_poll = now + period;  // fell behind
    }
    return link.request_outstanding ? std::min(link.reply_due, link.next_poll) : link.next_poll;
  }
  // Binary: HELLO until INFO comes, and again whenever the samples stop (a board that reset and
  // whose banner was lost in a damaged frame, or that was switched back by another program).
  const bool needs_hello = !link.info_seen || counters_.stale.load(std::memory_order_relaxed);
  if (!needs_hello) return kNever;
  if (now >= link.next_hello) {
    const auto rate = static_cast<std::uint16_t>(std::lround(stream_rate_));
    Send(link, imu::EncodeSwitchToBinary(rate, link.tx_seq++), "HELLO", now);
    link.next_hello = now + Seconds(reconnect_interval_);
  }
  return link.next_hello;
}

bool ImuLink::Send(Link& link, const std::string& bytes, const char* what, Clock::time_point now) {
  const ssize_t written = ::write(link.port.fd(), bytes.data(), bytes.size());
  if (written == static_cast<ssize_t>(bytes.size())) {
    LinkCounters::Increment(counters_.frames_sent);
    return true;
  }
  LinkCounters::Increment(counters_.send_failures);
  if (written < 0) {
    LogFault(link, now, "%s: cannot send a %s: %s", device_.c_str(), what, std::strerror(errno));
  } else {
    LogFault(link, now, "%s: sent %zd of the %zu bytes of a %s", device_.c_str(), written,
             bytes.size(), what);
  }
  return false;
}

void ImuLink::Publish(Link& link, const Reading& reading, Clock::time_point now) {
  const std::uint64_t tail = queue_tail_.load(std::memory_order_relaxed);
  if (tail - queue_head_.load(std::memory_order_acquire) < kQueueSize) {
    queue_[tail % kQueueSize] = reading;
    queue_tail_.store(tail + 1, std::memory_order_release);
  } else if (queue_overflowed_.fetch_add(1, std::memory_order_relaxed) == 0) {
    log().Error("queue full: the component has not stepped for %zu readings; dropping new ones",
                kQueueSize);
  }
  link.data_seen = true;
  link.fresh_until = now + Seconds(stale_deadline_);
  if (counters_.stale.load(std::memory_order_relaxed)) {
    counters_.stale = false;
    log().Info("data from %s is fresh", device_.c_str());
  }
}

void ImuLink::CheckFreshness(const Link& link, Clock::time_point now) {
  if (counters_.stale.load(std::memory_order_relaxed) || now < link.fresh_until) return;
  log().Warn("no valid data from %s for %g s: outputs stale (nothing written) until data returns",
             device_.c_str(), stale_deadline_);
  counters_.stale = true;
  LinkCounters::Increment(counters_.stale_events);
}

void ImuLink::LogFault(Link& link, Clock::time_point now, const char* format, ...) {
  ReportSuppressedFaults(link, now);
  if (!link.fault_log.Admit(now)) return;
  va_list args;
  va_start(args, format);
  log().Log(LogLevel::kWarn, format, args);
  va_end(args);
}

void ImuLink::ReportSuppressedFaults(Link& link, Clock::time_point now) {
  if (const std::uint64_t left_out = link.fault_log.Rollover(now); left_out > 0) {
    log().Warn("%llu more faults on %s in the last second were not logged (health counts them all)",
               static_cast<unsigned long long>(left_out), device_.c_str());
  }
}

}  // namespace plexus::neck
