#include "pneunet/rig_driver/rig_driver.h"

#include <algorithm>
#include <cmath>

namespace plexus::pneunet {

using serial::Seconds;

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

RigDriver::~RigDriver() { serial_.Stop(); }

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
  command_period_ = Seconds(1.0 / command_rate_);
  // The device is not opened here: a rig is often started before the board is plugged in, and
  // the link thread connects whenever it appears (README.md).
  return Status::Ok();
}

Status RigDriver::Activate() {
  commanded_permille_ = 0;
  steps_ = 0;
  link_ = Link{};
  readings_.Reset();
  return serial_.Start({.device = device_,
                        .baud = baud_,
                        .baud_name = ChoiceName(baud_),
                        .reconnect_interval = reconnect_interval_,
                        .lost_note = "the board's watchdog closes the valve"});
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

  msg::Scalar sample;
  readings_.Drain([&](const rig::Reading& reading) {
    sample.value(rig::AdcToOhms(reading.adc, divider_));
    resistance_.Write(sample);
    sample.value(reading.duty_permille * 100.0 / rig::kDutyFullScale);
    applied_duty_.Write(sample);
  });

  msg::LinkHealth health;
  serial_.counters().CopyTo(health);
  health_.Write(health);
  return StepResult::kOk;
}

void RigDriver::Deactivate() { serial_.Stop(); }

// ---- The link thread: the protocol's side of serial_. ----

void RigDriver::Connected(Clock::time_point now) {
  link_.frame_seen = false;
  link_.reading_seen = false;
  link_.silence_reported = false;
  link_.connected_at = now;
  link_.sequence.Restart();
  link_.next_command = now;  // duty 0 right away: nothing is fresh yet
}

void RigDriver::Received(std::string_view bytes, Clock::time_point now) {
  link_.events.clear();
  link_.framer.Feed(bytes, link_.events);
  HandleEvents(now);
}

void RigDriver::Lost(Clock::time_point now) {
  link_.events.clear();
  link_.framer.Restart(link_.events);
  HandleEvents(now);
}

RigDriver::Clock::time_point RigDriver::Serve(Clock::time_point now) {
  CheckFreshness(now);
  CheckStepping(now);
  if (now >= link_.next_command) {
    SendDuty(DutyToSend(), now);
    link_.next_command += command_period_;
    if (link_.next_command <= now) link_.next_command = now + command_period_;  // fell behind
  }
  Clock::time_point wake = link_.next_command;
  if (!serial_.stale()) wake = std::min(wake, link_.fresh_until);
  if (link_.steps_seen > 0 && !link_.step_stalled) wake = std::min(wake, link_.stepping_until);
  return wake;
}

// Close the valve before letting go of the board.
void RigDriver::Stopping(Clock::time_point now) { SendDuty(0, now); }

void RigDriver::HandleEvents(Clock::time_point now) {
  for (const rig::StreamEvent& event : link_.events) Handle(event, now);
}

void RigDriver::Handle(const rig::StreamEvent& event, Clock::time_point now) {
  if (const auto* fault = std::get_if<rig::StreamFault>(&event)) {
    serial_.Fault(*fault, now);
    return;
  }
  const rig::ReceivedFrame& received = std::get<rig::ReceivedFrame>(event);
  serial::LinkCounters::Increment(serial_.counters().frames_ok);
  if (const auto* reading = std::get_if<rig::Reading>(&received.frame)) {
    HandleReading(*reading, received.offset, now);
  } else if (const auto* hello = std::get_if<rig::Hello>(&received.frame)) {
    if (link_.frame_seen) {
      serial::LinkCounters::Increment(serial_.counters().device_resets);
      serial_.LogFault(now, "%s byte %llu: the board reset (reset cause 0x%02X)", device_.c_str(),
                       static_cast<unsigned long long>(received.offset), hello->reset_cause);
    } else {
      log().Info("board on %s started: protocol %u, reset cause 0x%02X", device_.c_str(),
                 hello->firmware, hello->reset_cause);
    }
    link_.wrong_protocol = hello->firmware != rig::kProtocolVersion;
    if (link_.wrong_protocol) {
      log().Error(
          "the board on %s speaks protocol %u, this driver %u: its readings are ignored "
          "and the valve stays closed; flash plugins/pneunet/rig_driver/firmware/"
          "pneunet_rig",
          device_.c_str(), hello->firmware, rig::kProtocolVersion);
    }
    link_.sequence.Restart();
  }
  link_.frame_seen = true;
}

void RigDriver::HandleReading(const rig::Reading& reading, std::uint64_t offset,
                              Clock::time_point now) {
  if (link_.wrong_protocol) return;
  // Old data (a repeated reading) is neither published nor fresh, so a board stuck repeating
  // itself closes the valve.
  if (!serial_.Sequence(link_.sequence.Observe(reading.seq), reading.seq, offset, "reading",
                        " without a hello: the board reset", now)) {
    return;
  }
  if (!readings_.Push(reading) && readings_.dropped() == 1) {
    log().Error(
        "readings queue full: the component has not stepped for %zu readings; dropping "
        "new ones",
        readings_.kCapacity);
  }
  link_.reading_seen = true;
  link_.fresh_until = now + Seconds(stale_deadline_);
  SetStale(false, now);
}

std::uint32_t RigDriver::DutyToSend() const {
  if (serial_.stale() || link_.step_stalled) return 0;
  return commanded_permille_.load(std::memory_order_relaxed);
}

void RigDriver::SendDuty(std::uint32_t permille, Clock::time_point now) {
  serial_.Send(rig::Encode(rig::DutyCommand{.seq = link_.command_seq++, .duty_permille = permille}),
               "duty command", now);
}

void RigDriver::CheckFreshness(Clock::time_point now) {
  if (!link_.reading_seen && !link_.silence_reported &&
      now - link_.connected_at >= Seconds(stale_deadline_)) {
    // A board that never speaks: no firmware, another program on it, or another baud rate.
    log().Warn(
        "no reading from %s since connecting %g s ago (is pneunet_rig flashed, at %s "
        "baud?); the valve stays closed",
        device_.c_str(), stale_deadline_, ChoiceName(baud_).c_str());
    link_.silence_reported = true;
  }
  if (serial_.stale() || now < link_.fresh_until) return;
  log().Warn("no valid reading from %s for %g s: valve closed (duty 0) until readings return",
             device_.c_str(), stale_deadline_);
  SetStale(true, now);
}

void RigDriver::CheckStepping(Clock::time_point now) {
  const std::uint64_t steps = steps_.load(std::memory_order_acquire);
  if (steps != link_.steps_seen) {
    link_.steps_seen = steps;
    // The next step is due a period later; the deadline applies on top of that.
    link_.stepping_until =
        now + Seconds(stale_deadline_) +
        std::chrono::nanoseconds(step_period_ns_.load(std::memory_order_relaxed));
    if (link_.step_stalled) {
      log().Info("stepping again: the valve follows the duty input");
      link_.step_stalled = false;
    }
    return;
  }
  if (steps == 0 || link_.step_stalled || now < link_.stepping_until) return;
  log().Warn("not stepped for %g s past its period: valve closed (duty 0) until it steps again",
             stale_deadline_);
  link_.step_stalled = true;
  SendDuty(0, now);
}

void RigDriver::SetStale(bool stale, Clock::time_point now) {
  if (!serial_.SetStale(stale)) return;
  if (!stale) {
    log().Info("readings from %s are fresh: the valve follows the duty input", device_.c_str());
    return;
  }
  SendDuty(0, now);  // now, not at the next command
}

}  // namespace plexus::pneunet
