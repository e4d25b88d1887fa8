#include "neck/imu_link/imu_link.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "orientation/estimator_component/message_conversion.h"

namespace plexus::neck {

using serial::Nanoseconds;
using serial::Seconds;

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

ImuLink::~ImuLink() { serial_.Stop(); }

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
  link_ = Link{};
  queue_.Reset();
  char connected_note[96];
  std::snprintf(connected_note, sizeof connected_note,
                "; waiting up to %g s for the board's banner", banner_timeout_);
  return serial_.Start({.device = device_,
                        .baud = baud_,
                        .baud_name = ChoiceName(baud_),
                        .reconnect_interval = reconnect_interval_,
                        .connected_note = connected_note,
                        .lost_note = "outputs stale"});
}

StepResult ImuLink::Step(const StepContext& context) {
  // Host stamps (steady clock) into graph time: the graph's now is the steady clock's now.
  const std::int64_t steady_now = Nanoseconds(Clock::now());
  queue_.Drain([&](const Reading& reading) {
    const std::int64_t stamp =
        std::max<std::int64_t>(context.now_ns - (steady_now - reading.host_ns), 1);
    if (reading.legacy) {
      msg::Scalar value;
      value.header().stamp_ns(static_cast<std::uint64_t>(stamp));
      value.value(reading.angles.inclination);
      inclination_.Write(value);
      value.value(reading.angles.orientation);
      orientation_.Write(value);
      return;
    }
    msg::ImuSample sample;
    sample.header().stamp_ns(static_cast<std::uint64_t>(stamp));
    sample.specific_force(
        orientation::ToMessage(Eigen::Vector3d(reading.sample.specific_force.data())));
    sample.angular_velocity(
        orientation::ToMessage(Eigen::Vector3d(reading.sample.angular_velocity.data())));
    sample.magnetic_field(
        orientation::ToMessage(Eigen::Vector3d(reading.sample.magnetic_field.data())));
    sample.magnetic_field_new(reading.sample.magnetic_field_new);
    // The MPU-9250 has no calibration status.
    sample.calibration().gyroscope(255);
    sample.calibration().accelerometer(255);
    sample.calibration().magnetometer(255);
    sample.calibration().system(255);
    imu_.Write(sample);
  });

  msg::LinkHealth health;
  serial_.counters().CopyTo(health);
  health_.Write(health);
  return StepResult::kOk;
}

void ImuLink::Deactivate() { serial_.Stop(); }

// ---- The link thread: the protocol's side of serial_. ----

void ImuLink::Connected(Clock::time_point now) {
  link_.events.clear();
  link_.connected_at = now;
  link_.last_byte = now;
  link_.banner_seen = false;
  link_.banner_wait_over = banner_timeout_ == 0.0;
  link_.data_seen = false;
  link_.info_seen = false;
  link_.request_outstanding = false;
  link_.next_poll = now;
  link_.next_hello = now;
  link_.sequence.Restart();
  link_.device_clock.Restart();
}

void ImuLink::Received(std::string_view bytes, Clock::time_point now) {
  link_.last_byte = now;
  link_.events.clear();
  link_.receiver.Feed(bytes, link_.events);
  HandleEvents(now);
}

void ImuLink::Lost(Clock::time_point now) {
  link_.events.clear();
  link_.receiver.Restart(link_.events);
  HandleEvents(now);
}

ImuLink::Clock::time_point ImuLink::Serve(Clock::time_point now) {
  CheckFreshness(now);
  if (link_.receiver.pending() && now - link_.last_byte >= quiet_gap_) {
    link_.events.clear();
    link_.receiver.Gap(link_.events);
    HandleEvents(now);
  }
  Clock::time_point wake = Talk(now);
  if (!serial_.stale()) wake = std::min(wake, link_.fresh_until);
  if (link_.receiver.pending()) wake = std::min(wake, link_.last_byte + quiet_gap_);
  return wake;
}

void ImuLink::Stopping(Clock::time_point now) {
  // A board left streaming would talk to the next program that opens it; send it back to its
  // boot mode.
  if (!link_.info_seen) return;
  serial_.Send(imu::Encode(imu::Frame{.seq = link_.tx_seq++, .message = imu::Legacy{}}), "LEGACY",
               now);
}

void ImuLink::HandleEvents(Clock::time_point now) {
  for (const imu::StreamEvent& event : link_.events) Handle(event, now);
}

void ImuLink::Handle(const imu::StreamEvent& event, Clock::time_point now) {
  if (const auto* fault = std::get_if<imu::StreamFault>(&event)) {
    serial_.Fault(*fault, now);
    return;
  }
  serial::LinkCounters::Increment(serial_.counters().frames_ok);
  if (const auto* banner = std::get_if<imu::ReceivedBanner>(&event)) {
    HandleBanner(banner->offset, now);
  } else if (const auto* reply = std::get_if<imu::ReceivedReading>(&event)) {
    // A reply in binary mode is the last of the legacy ones, answered before the switch.
    if (mode_ != Mode::kLegacy) return;
    link_.request_outstanding = false;
    Publish(Reading{.legacy = true, .angles = reply->reading, .host_ns = Nanoseconds(now)}, now);
  } else if (const auto* frame = std::get_if<imu::ReceivedFrame>(&event)) {
    HandleFrame(*frame, now);
  }
}

void ImuLink::HandleBanner(std::uint64_t offset, Clock::time_point now) {
  if (link_.banner_seen || link_.data_seen) {
    serial::LinkCounters::Increment(serial_.counters().device_resets);
    serial_.LogFault(now, "%s byte %llu: the board reset (its banner again)", device_.c_str(),
                     static_cast<unsigned long long>(offset));
  } else {
    log().Info("board on %s calibrated (banner after %.1f s)", device_.c_str(),
               std::chrono::duration<double>(now - link_.connected_at).count());
  }
  link_.banner_seen = true;
  link_.banner_wait_over = true;
  // The board is in legacy mode again, with its counters restarted.
  link_.request_outstanding = false;
  link_.info_seen = false;
  link_.next_poll = now;
  link_.next_hello = now;
  link_.sequence.Restart();
  link_.device_clock.Restart();
}

void ImuLink::HandleFrame(const imu::ReceivedFrame& received, Clock::time_point now) {
  if (const auto* info = std::get_if<imu::Info>(&received.frame.message)) {
    if (!link_.info_seen) {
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
    link_.info_seen = true;
    link_.banner_wait_over = true;
    link_.mag_asa = info->mag_asa;
    link_.sequence.Restart();
    link_.sequence.Observe(received.frame.seq);
    link_.device_clock.Restart();
    return;
  }
  const auto* sample = std::get_if<imu::Sample>(&received.frame.message);
  if (sample == nullptr) return;  // the receiver passes the host nothing else
  if (mode_ != Mode::kBinary) return;
  if (!link_.info_seen) {
    // A board still streaming for an earlier host: its magnetometer adjustment comes with INFO.
    link_.next_hello = std::min(link_.next_hello, now);
    return;
  }
  const auto order = link_.sequence.Observe(received.frame.seq);
  if (!serial_.Sequence(order, received.frame.seq, received.offset, "sample",
                        ": the board restarted", now)) {
    return;
  }
  if (order.verdict == serial::SequenceTracker<std::uint16_t>::Verdict::kRestarted) {
    link_.device_clock.Restart();
  }
  const std::int64_t taken = link_.device_clock.ToHost(received.frame.device_us, Nanoseconds(now));
  Publish(Reading{.sample = imu::ToSi(*sample, link_.mag_asa, mag_axes_), .host_ns = taken}, now);
}

ImuLink::Clock::time_point ImuLink::Talk(Clock::time_point now) {
  if (!link_.banner_wait_over) {
    const Clock::time_point banner_due = link_.connected_at + Seconds(banner_timeout_);
    if (now < banner_due) return banner_due;
    link_.banner_wait_over = true;
    log().Warn(
        "no banner from %s within %g s of connecting (a board that did not reset when opened, "
        "or not running neck_imu at %s baud?): talking to it anyway",
        device_.c_str(), banner_timeout_, ChoiceName(baud_).c_str());
  }
  if (mode_ == Mode::kLegacy) {
    if (link_.request_outstanding && now >= link_.reply_due) {
      link_.request_outstanding = false;
      serial::LinkCounters::Increment(serial_.counters().frames_missed);
      serial_.LogFault(now, "%s: no reply to 'i' within %.1f ms", device_.c_str(),
                       std::chrono::duration<double, std::milli>(reply_timeout_).count());
    }
    if (!link_.request_outstanding && now >= link_.next_poll) {
      serial_.Send("i", "request", now);
      link_.request_outstanding = true;
      link_.reply_due = now + reply_timeout_;
      const Clock::duration period = Seconds(1.0 / poll_rate_);
      link_.next_poll += period;
      if (link_.next_poll <= now) link_.next_poll = now + period;  // fell behind
    }
    return link_.request_outstanding ? std::min(link_.reply_due, link_.next_poll) : link_.next_poll;
  }
  // Binary: HELLO until INFO comes, and again whenever the samples stop (a board that reset and
  // whose banner was lost in a damaged frame, or that was switched back by another program).
  const bool needs_hello = !link_.info_seen || serial_.stale();
  if (!needs_hello) return serial::SerialLink::kNever;
  if (now >= link_.next_hello) {
    const auto rate = static_cast<std::uint16_t>(std::lround(stream_rate_));
    serial_.Send(imu::EncodeSwitchToBinary(rate, link_.tx_seq++), "HELLO", now);
    link_.next_hello = now + Seconds(reconnect_interval_);
  }
  return link_.next_hello;
}

void ImuLink::Publish(const Reading& reading, Clock::time_point now) {
  if (!queue_.Push(reading) && queue_.dropped() == 1) {
    log().Error("queue full: the component has not stepped for %zu readings; dropping new ones",
                queue_.kCapacity);
  }
  link_.data_seen = true;
  link_.fresh_until = now + Seconds(stale_deadline_);
  if (serial_.SetStale(false)) log().Info("data from %s is fresh", device_.c_str());
}

void ImuLink::CheckFreshness(Clock::time_point now) {
  if (serial_.stale() || now < link_.fresh_until) return;
  log().Warn("no valid data from %s for %g s: outputs stale (nothing written) until data returns",
             device_.c_str(), stale_deadline_);
  serial_.SetStale(true);
}

}  // namespace plexus::neck
