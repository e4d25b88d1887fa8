// File: neck/imu_link/imu_link.h
//
// neck/ImuLink: the soft neck's MPU-9250 on an Arduino over a serial line (PROTOCOL.md). In
// legacy mode it polls the paper's firmware with 'i' and publishes its inclination and
// orientation; in binary mode it switches the board to the framed stream and publishes raw
// 9-axis samples in SI units. A link thread (serial::SerialLink) does the I/O; Step() only drains a
// queue. README.md gives the threads, the timing rules and the failure modes.
#pragma once

#include <termios.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/serial/reading_queue.h"
#include "common/serial/sequence_tracker.h"
#include "common/serial/serial_link.h"
#include "neck/imu_link/imu_protocol.h"
#include "plexus/component.h"
#include "plexus/msg/diagnostics.h"
#include "plexus/msg/orientation.h"
#include "plexus/msg/signals.h"

namespace plexus::neck {

class ImuLink final : public Component, private serial::SerialLink::Protocol {
 public:
  static constexpr double kDefaultRateHz = 200.0;

  enum class Mode { kLegacy, kBinary };

  ImuLink();
  ~ImuLink() override;

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Deactivate() override;

 private:
  using Clock = serial::SerialLink::Clock;

  // A reading on its way from the link thread to Step().
  struct Reading {
    bool legacy = false;
    imu::LegacyReading angles;  // legacy
    imu::SiSample sample;       // binary
    std::int64_t host_ns = 0;   // steady clock: when the board took it (binary) or replied
  };
  // The conversation with the board: the link thread's alone while it runs.
  struct Link {
    imu::StreamReceiver receiver{imu::Receiver::kHost};
    serial::SequenceTracker<std::uint16_t> sequence;
    imu::DeviceClock device_clock;
    std::vector<imu::StreamEvent> events;
    Clock::time_point connected_at{};
    Clock::time_point last_byte{};
    bool banner_seen = false;       // on this connection
    bool banner_wait_over = false;  // seen, or banner_timeout passed without it
    bool data_seen = false;         // a reading or sample came on this connection
    bool info_seen = false;         // binary: the board answered HELLO on this connection
    std::array<std::uint8_t, 3> mag_asa{128, 128, 128};
    bool request_outstanding = false;  // legacy: an 'i' without its reply yet
    Clock::time_point reply_due{};
    Clock::time_point next_poll{};
    Clock::time_point next_hello{};
    std::uint16_t tx_seq = 0;
    Clock::time_point fresh_until{};
  };

  // serial::SerialLink::Protocol.
  void Connected(Clock::time_point now) override;
  void Received(std::string_view bytes, Clock::time_point now) override;
  void Lost(Clock::time_point now) override;
  Clock::time_point Serve(Clock::time_point now) override;
  void Stopping(Clock::time_point now) override;

  // Handles the receiver's events in link_.events.
  void HandleEvents(Clock::time_point now);
  void Handle(const imu::StreamEvent& event, Clock::time_point now);
  void HandleBanner(std::uint64_t offset, Clock::time_point now);
  void HandleFrame(const imu::ReceivedFrame& received, Clock::time_point now);
  // Sends what is due (a poll, a HELLO) and returns when something is due next.
  Clock::time_point Talk(Clock::time_point now);
  void Publish(const Reading& reading, Clock::time_point now);
  void CheckFreshness(Clock::time_point now);

  const std::string& device_;
  const speed_t& baud_;
  const Mode& mode_;
  const double& poll_rate_;
  const double& usb_latency_;
  const double& stream_rate_;
  const imu::MagAxes& mag_axes_;
  const double& banner_timeout_;
  const double& stale_deadline_;
  const double& reconnect_interval_;
  Output<msg::ImuSample>& imu_;
  Output<msg::Scalar>& inclination_;
  Output<msg::Scalar>& orientation_;
  Output<msg::LinkHealth>& health_;

  // From Configure(): the lab's reply timeout and the quiet time that ends a frame in progress.
  Clock::duration reply_timeout_{};
  Clock::duration quiet_gap_{};

  Link link_;
  // Link thread -> Step(); 512: 2.5 s of the 200 Hz stream.
  serial::ReadingQueue<Reading, 512> queue_;
  serial::SerialLink serial_{log(), *this};
};

}  // namespace plexus::neck
