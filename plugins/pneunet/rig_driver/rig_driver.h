// File: pneunet/rig_driver/rig_driver.h
//
// pneunet/RigDriver: the PneuNet rig's Arduino Mega over a serial line (PROTOCOL.md). The board
// streams flex sensor readings; the driver publishes them as resistances and sends the valve's
// duty cycle back, and closes the valve (duty 0 on the wire) whenever no valid reading arrived
// within stale_deadline. README.md gives the threads, the safety rules and the failure modes.
#pragma once

#include <termios.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "common/serial/link_health.h"
#include "common/serial/serial_port.h"
#include "plexus/component.h"
#include "plexus/msg/diagnostics.h"
#include "plexus/msg/signals.h"
#include "pneunet/rig_driver/rig_protocol.h"

namespace plexus::pneunet {

class RigDriver final : public Component {
 public:
  static constexpr double kDefaultRateHz = 100.0;

  RigDriver();
  ~RigDriver() override;

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Deactivate() override;

 private:
  using Clock = std::chrono::steady_clock;

  // What the link thread alone owns while it runs.
  struct Link {
    serial::SerialPort port;
    rig::LineFramer framer{rig::Receiver::kHost};
    rig::SequenceTracker sequence;
    std::vector<rig::StreamEvent> events;
    bool frame_seen = false;  // a frame arrived on this connection
    // The board's hello named another protocol version: its readings cannot be trusted, so they
    // are neither published nor fresh, and the valve stays closed until it is reflashed.
    bool wrong_protocol = false;
    bool reading_seen = false;      // ... a reading did
    bool silence_reported = false;  // no reading came within stale_deadline of connecting
    Clock::time_point connected_at{};
    // The component's steps, as the link thread last saw them, and until when the newest one
    // keeps the commanded duty valid.
    std::uint64_t steps_seen = 0;
    Clock::time_point stepping_until{};
    bool step_stalled = false;
    Clock::time_point fresh_until{};  // the newest valid reading's time plus stale_deadline
    Clock::time_point next_command{};
    // The earliest next attempt to open the device, so that a device that fails as soon as it
    // opens is not reopened in a busy loop.
    Clock::time_point next_connect{};
    std::uint32_t command_seq = 0;
    std::string last_open_error;
    serial::FaultLogLimiter fault_log;
  };
  static constexpr std::size_t kReadingQueueSize = 256;  // 2.5 s of the board's readings

  void LinkLoop();
  // Waits up to `timeout` for Deactivate(); true when it came.
  bool WaitForStop(Clock::duration timeout);
  void Connect(Link& link, Clock::time_point now);
  void Disconnect(Link& link, const std::string& why, Clock::time_point now);
  // Reads what the device has; false when the link went away.
  bool Receive(Link& link);
  void Handle(Link& link, const rig::StreamEvent& event, Clock::time_point now);
  void HandleReading(Link& link, const rig::Reading& reading, std::uint64_t offset,
                     Clock::time_point now);
  // The duty the board gets now: the commanded one, or 0 while the readings are stale or the
  // component is not stepping.
  std::uint32_t DutyToSend(const Link& link) const;
  void SendDuty(Link& link, std::uint32_t permille, Clock::time_point now);
  // Marks the readings stale when their deadline has passed; sends duty 0 at that moment.
  void CheckFreshness(Link& link, Clock::time_point now);
  void SetStale(Link& link, bool stale, Clock::time_point now);
  // A commanded duty is only as fresh as the step that commanded it: when the host stops stepping
  // the component (an executor stuck elsewhere, a fault), the valve closes too.
  void CheckStepping(Link& link, Clock::time_point now);
  // Logs a fault line (a warning) unless kFaultLinesPerSecond came this second already; the
  // count of those left out is logged when the second is over.
  void LogFault(Link& link, Clock::time_point now, const char* format, ...)
      __attribute__((format(printf, 4, 5)));
  void ReportSuppressedFaults(Link& link, Clock::time_point now);
  void StopLink();

  const std::string& device_;
  const speed_t& baud_;
  const double& divider_resistor_;
  const double& divider_supply_;
  const double& adc_reference_;
  const double& stale_deadline_;
  const double& reconnect_interval_;
  const double& command_rate_;
  Input<msg::Scalar>& duty_;
  Output<msg::Scalar>& resistance_;
  Output<msg::Scalar>& applied_duty_;
  Output<msg::LinkHealth>& health_;

  rig::Divider divider_;

  // Step() -> link thread: the commanded duty, permille; steps so far and their period.
  std::atomic<std::uint32_t> commanded_permille_{0};
  std::atomic<std::uint64_t> steps_{0};
  std::atomic<TimeNs> step_period_ns_{0};
  // Link thread -> Step(): readings, single producer, single consumer.
  std::array<rig::Reading, kReadingQueueSize> readings_{};
  alignas(64) std::atomic<std::uint64_t> readings_head_{0};  // next to take (Step)
  alignas(64) std::atomic<std::uint64_t> readings_tail_{0};  // next to fill (link thread)
  std::atomic<std::uint64_t> readings_overflowed_{0};
  serial::LinkCounters counters_;

  int stop_fd_ = -1;  // an eventfd that wakes the link thread to stop
  std::thread link_thread_;
};

}  // namespace plexus::pneunet
