// File: hand/sensor_hub/sensor_hub.h
//
// hand/SensorHub: the hand's eleven BNO055 behind the sensor hub (PROTOCOL.md, HHP v1), over a
// serial line or UDP. At activation it sets the hub's mode and rate (SET_MODE, again after every
// hub reset) and restores each sensor's calibration saved under its UNIQUE_ID; it saves a
// sensor's calibration once it is fully calibrated. Each IMU_FRAME becomes one ImuSample per
// sensor (imu_<name> of the layout) stamped in host time through the hub clock's map, and in a
// fusion mode the chip's orientation (orientation_<name>). A link thread (serial::SerialLink or
// UdpLink) does the I/O; Step() drains a queue. README.md gives the faults and their counters.
#pragma once

#include <termios.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/serial/reading_queue.h"
#include "common/serial/sequence_tracker.h"
#include "common/serial/serial_link.h"
#include "hand/layout/hand_layout.h"
#include "hand/sensor_hub/hub_clock.h"
#include "hand/sensor_hub/hub_protocol.h"
#include "hand/sensor_hub/udp_link.h"
#include "plexus/component.h"
#include "plexus/msg/diagnostics.h"
#include "plexus/msg/hand.h"
#include "plexus/msg/orientation.h"

namespace plexus::hand {

// Where the hub is: "serial:DEVICE[?baud=N]" or "udp:ADDRESS:PORT[?hub=ADDRESS:PORT]".
struct HubLinkAddress {
  bool udp = false;
  std::string device;  // serial
  speed_t baud = B2000000;
  std::string baud_name = "2000000";
  std::string bind = "0.0.0.0";  // udp: the local address and port
  int port = 7781;
  std::optional<std::string> hub;  // udp: where to send before the hub has spoken
};
// Parses `link`; an error quotes it and says what is valid.
Status ParseHubLink(std::string_view link, HubLinkAddress& address);

class SensorHub final : public Component,
                        private serial::SerialLink::Protocol,
                        private hub::UdpLink::Protocol {
 public:
  static constexpr double kDefaultRateHz = 200.0;

  SensorHub();
  ~SensorHub() override;

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Deactivate() override;

 private:
  using Clock = serial::SerialLink::Clock;

  struct Reading {
    std::uint8_t sensor = 0;
    bool fusion = false;
    bool mag_new = false;
    hub::CalibStat calib;
    hub::SiReading si;
    std::int64_t host_ns = 0;  // steady clock: when the sensor was read
  };
  // Fault counts per sensor: written by the link thread, read by Step().
  struct SensorCounters {
    std::atomic<bool> present{false};
    std::atomic<std::uint8_t> calib_stat{0};
    std::atomic<std::uint64_t> samples{0}, missing{0}, stuck{0}, stale{0}, bus_errors{0};
  };
  // What the link thread keeps per sensor.
  struct SensorState {
    hub::SensorEntry last{};
    int repeats = 0;
    bool known = false;  // HUB_STATUS told its uid
    hub::Uid uid{};
    bool restored = false;  // calibration restored (or none saved) on this hub boot
    bool saved = false;     // calibration saved on this hub boot
    // The SET_CALIB sent on this hub boot, and whether the hub acknowledged it: the chip then
    // runs on a profile saved fully calibrated, whatever its own CALIB_STAT says.
    std::optional<std::uint16_t> profile_seq;
    bool profile = false;
  };
  // The conversation with the hub: the link thread's alone while it runs.
  struct Link {
    hub::StreamReceiver receiver{hub::Sender::kHub};
    serial::SequenceTracker<std::uint16_t> sequence;
    hub::HubClock clock;
    std::vector<hub::StreamEvent> events;
    Clock::time_point last_byte{};
    bool mode_acked = false;
    std::uint16_t mode_seq = 0;
    Clock::time_point next_mode{};
    std::uint16_t tx_seq = 0;
    Clock::time_point fresh_until{};
    std::array<SensorState, kSensorCount> sensors{};
  };

  // Both links' protocol (the same calls; Received is a byte stream or a datagram).
  void Connected(Clock::time_point now) override;
  void Received(std::string_view bytes, Clock::time_point now) override;
  void Lost(Clock::time_point now) override;
  Clock::time_point Serve(Clock::time_point now) override;
  void Stopping(Clock::time_point now) override;

  serial::LinkCounters& counters();
  bool SetStale(bool stale);
  void LogFault(Clock::time_point now, const std::string& text);
  void Send(const hub::Message& message, Clock::time_point now);
  void CountFault(hub::FaultKind kind, std::uint64_t bytes, const std::string& text,
                  Clock::time_point now);
  void HandleFrame(const hub::Frame& frame, std::uint64_t offset, Clock::time_point now);
  void HandleImu(const hub::ImuFrame& imu, std::int64_t frame_host_ns, Clock::time_point now);
  void HandleStatus(const hub::HubStatus& status, Clock::time_point now);
  void HandleAck(const hub::Ack& ack, Clock::time_point now);
  void SaveCalibration(const hub::CalibBlob& blob);
  void HubRestarted();
  std::string CalibrationPath(const hub::Uid& uid) const;

  const std::string& link_text_;
  const std::uint8_t& opr_mode_;
  const double& rate_;
  const std::int64_t& stuck_frames_;
  const std::string& calibration_dir_;
  const double& stale_deadline_;
  const double& reconnect_interval_;
  std::array<Output<msg::ImuSample>*, kSensorCount> imu_{};
  std::array<Output<msg::OrientationEstimate>*, kSensorCount> orientation_{};
  Output<msg::LinkHealth>& health_;
  Output<msg::HubSensorHealth>& sensor_health_;

  HubLinkAddress address_;
  Clock::duration quiet_gap_{};
  Link link_;
  std::array<SensorCounters, kSensorCount> sensor_counters_{};
  // Link thread -> Step(); 2048: about 1.8 s of eleven sensors at 100 Hz.
  serial::ReadingQueue<Reading, 2048> queue_;
  serial::FaultLogLimiter fault_log_;
  serial::SerialLink serial_{log(), *this};
  hub::UdpLink udp_{log(), *this};
};

}  // namespace plexus::hand
