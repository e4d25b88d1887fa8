// File: pneunet/rig_driver/rig_driver.h
//
// pneunet/RigDriver: the PneuNet rig's Arduino Mega over a serial line (PROTOCOL.md). The board
// streams flex sensor readings; the driver publishes them as resistances and sends the valve's
// duty cycle back, and closes the valve (duty 0 on the wire) whenever no valid reading arrived
// within stale_deadline. A link thread (serial::SerialLink) does the I/O. README.md gives the
// threads, the safety rules and the failure modes.
#pragma once

#include <termios.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/serial/reading_queue.h"
#include "common/serial/serial_link.h"
#include "plexus/component.h"
#include "plexus/msg/diagnostics.h"
#include "plexus/msg/signals.h"
#include "pneunet/rig_driver/rig_protocol.h"

namespace plexus::pneunet {

class RigDriver final : public Component, private serial::SerialLink::Protocol {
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
  using Clock = serial::SerialLink::Clock;

  // The conversation with the board: the link thread's alone while it runs.
  struct Link {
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
    std::uint32_t command_seq = 0;
  };

  // serial::SerialLink::Protocol.
  void Connected(Clock::time_point now) override;
  void Received(std::string_view bytes, Clock::time_point now) override;
  void Lost(Clock::time_point now) override;
  Clock::time_point Serve(Clock::time_point now) override;
  void Stopping(Clock::time_point now) override;

  // Handles the framer's events in link_.events.
  void HandleEvents(Clock::time_point now);
  void Handle(const rig::StreamEvent& event, Clock::time_point now);
  void HandleReading(const rig::Reading& reading, std::uint64_t offset, Clock::time_point now);
  // The duty the board gets now: the commanded one, or 0 while the readings are stale or the
  // component is not stepping.
  std::uint32_t DutyToSend() const;
  void SendDuty(std::uint32_t permille, Clock::time_point now);
  // Marks the readings stale when their deadline has passed; sends duty 0 at that moment.
  void CheckFreshness(Clock::time_point now);
  void SetStale(bool stale, Clock::time_point now);
  // A commanded duty is only as fresh as the step that commanded it: when the host stops stepping
  // the component (an executor stuck elsewhere, a fault), the valve closes too.
  void CheckStepping(Clock::time_point now);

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
  Clock::duration command_period_{};  // from Configure()

  // Step() -> link thread: the commanded duty, permille; steps so far and their period.
  std::atomic<std::uint32_t> commanded_permille_{0};
  std::atomic<std::uint64_t> steps_{0};
  std::atomic<TimeNs> step_period_ns_{0};
  Link link_;
  // Link thread -> Step(); 256: 2.5 s of the board's readings.
  serial::ReadingQueue<rig::Reading, 256> readings_;
  serial::SerialLink serial_{log(), *this};
};

}  // namespace plexus::pneunet
