// File: neck/imu_link/imu_link.h
//
// neck/ImuLink: the soft neck's MPU-9250 on an Arduino over a serial line (PROTOCOL.md). In
// legacy mode it polls the paper's firmware with 'i' and publishes its inclination and
// orientation; in binary mode it switches the board to the framed stream and publishes raw
// 9-axis samples in SI units. A link thread does the I/O; Step() only drains a queue. README.md
// gives the threads, the timing rules and the failure modes.
#pragma once

#include <termios.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "common/serial/link_health.h"
#include "common/serial/sequence_tracker.h"
#include "common/serial/serial_port.h"
#include "neck/imu_link/imu_protocol.h"
#include "plexus/component.h"
#include "plexus/msg/diagnostics.h"
#include "plexus/msg/orientation.h"
#include "plexus/msg/signals.h"

namespace plexus::neck {

class ImuLink final : public Component {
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
  using Clock = std::chrono::steady_clock;

  // A reading on its way from the link thread to Step().
  struct Reading {
    bool legacy = false;
    imu::LegacyReading angles;  // legacy
    imu::SiSample sample;       // binary
    std::int64_t host_ns = 0;   // steady clock: when the board took it (binary) or replied
  };
  // What the link thread alone owns while it runs.
  struct Link {
    serial::SerialPort port;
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
    Clock::time_point next_connect{};
    std::string last_open_error;
    serial::FaultLogLimiter fault_log;
  };
  static constexpr std::size_t kQueueSize = 512;  // 2.5 s of the 200 Hz stream

  void LinkLoop();
  bool WaitForStop(Clock::duration timeout);
  void Connect(Link& link, Clock::time_point now);
  void Disconnect(Link& link, const std::string& why, Clock::time_point now);
  bool Receive(Link& link);
  void Handle(Link& link, const imu::StreamEvent& event, Clock::time_point now);
  void HandleBanner(Link& link, std::uint64_t offset, Clock::time_point now);
  void HandleFrame(Link& link, const imu::ReceivedFrame& received, Clock::time_point now);
  // Sends what is due (a poll, a HELLO) and returns when something is due next.
  Clock::time_point Talk(Link& link, Clock::time_point now);
  bool Send(Link& link, const std::string& bytes, const char* what, Clock::time_point now);
  void Publish(Link& link, const Reading& reading, Clock::time_point now);
  void CheckFreshness(const Link& link, Clock::time_point now);
  void LogFault(Link& link, Clock::time_point now, const char* format, ...)
      __attribute__((format(printf, 4, 5)));
  void ReportSuppressedFaults(Link& link, Clock::time_point now);
  void StopLink();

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

  // Link thread -> Step(): readings, single producer, single consumer.
  std::array<Reading, kQueueSize> queue_{};
  alignas(64) std::atomic<std::uint64_t> queue_head_{0};  // next to take (Step)
  alignas(64) std::atomic<std::uint64_t> queue_tail_{0};  // next to fill (link thread)
  std::atomic<std::uint64_t> queue_overflowed_{0};
  serial::LinkCounters counters_;

  int stop_fd_ = -1;  // an eventfd that wakes the link thread to stop
  std::thread link_thread_;
};

}  // namespace plexus::neck
