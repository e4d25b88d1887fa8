// File: hand/sensor_hub/simulated_hub.h
//
// The hand's sensor hub played on a pseudo-terminal or on loopback UDP, for tests of
// hand/SensorHub and for graphs run without the hand (hand_hub_sim): it speaks HHP v1
// (PROTOCOL.md) as firmware/hand_hub does, an IMU_FRAME every cycle at the SET_MODE rate (100 Hz
// from boot), a HUB_STATUS once a second and an ACK to every command, with calibration blobs
// kept per sensor. Each of the eleven sensors reads from a SensorSource (the default: a sensor at
// rest, flat, fully calibrated; the simulated hand and the BNO055 register model plug in here).
// Faults on demand: a sensor missing or stuck, bus errors, damaged frames, a reset, silence.
//
// Example:
//   SimulatedHub hub(SimulatedHub::Transport::kSerial);
//   harness.Set("link", "serial:" + hub.serial_path());
//   hub.WaitFor([&] { return hub.frames_sent() >= 100; }, std::chrono::seconds(5));
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "common/serial/pseudo_terminal.h"
#include "hand/sensor_hub/hub_protocol.h"

namespace plexus::hand::hub {

// What one sensor reads `t` seconds after the hub's boot, in its registers' units.
class SensorSource {
 public:
  virtual ~SensorSource() = default;
  // Fills acc, gyr, mag, quat, calib_stat and sys_status (and kStatusMagNew when the
  // magnetometer has a new reading); the hub sets id, present, fusion and dt_us.
  virtual void Read(double t, SensorEntry& entry) = 0;
};

// At rest and flat: 9.81 m/s^2 up, no rotation, a 40 uT field north and down, the identity
// quaternion, fully calibrated; a little deterministic noise on each axis (a few LSB), so that a
// healthy sensor never repeats itself exactly.
class RestingSource final : public SensorSource {
 public:
  explicit RestingSource(std::size_t sensor_id) : phase_(static_cast<double>(sensor_id)) {}
  void Read(double t, SensorEntry& entry) override;

 private:
  double phase_;
};

class SimulatedHub {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Transport { kSerial, kUdp };
  // As firmware/hand_hub: two sensors a bus (addresses 0x28 and 0x29), sensor i on bus i / 2.
  static constexpr std::size_t kBuses = 6;
  static constexpr std::uint8_t BusOf(std::size_t id) { return static_cast<std::uint8_t>(id / 2); }

  // kSerial: a fresh PTY (serial_path()). kUdp: a socket bound to 127.0.0.1 on a free port
  // (udp_port()) that sends to `host_port` on 127.0.0.1 (and answers where commands come from).
  explicit SimulatedHub(Transport transport, int host_port = 0);
  ~SimulatedHub();
  SimulatedHub(const SimulatedHub&) = delete;
  SimulatedHub& operator=(const SimulatedHub&) = delete;

  const std::string& serial_path() const { return pty_->slave_path(); }
  int udp_port() const { return udp_port_; }

  // Replaces sensor `id`'s source (any time).
  void set_source(std::size_t id, std::unique_ptr<SensorSource> source);
  // Called on the hub's thread after each IMU_FRAME went out, with the frame and the steady clock
  // (CLOCK_MONOTONIC) just after its write or sendto returned: the latency benchmark's stamps
  // (hand_hub_sim --stimulus-log). It runs under the hub's lock: it must not call the hub.
  using FrameObserver = std::function<void(const ImuFrame& frame, Clock::time_point sent)>;
  void set_frame_observer(FrameObserver observer);

  // The sensor's UNIQUE_ID (default: 0xA0 ... with its id in the last byte).
  Uid uid(std::size_t id) const;

  // ---- Faults. ----
  void SetMissing(std::size_t id, bool missing);  // not present: left out of IMU_FRAMEs
  void SetStuck(std::size_t id, bool stuck);      // repeats its last reading, as a hung chip
  void BusErrors(std::size_t id, int cycles);     // its next `cycles` reads fail
  void DamageNextFrames(int count);               // wrong CRCs
  // Reboots: clock and sequence from 0, sensors back to boot mode (NDOF, calibration lost).
  void Reset();
  void Silence();
  void Speak();

  // ---- What happened. ----
  std::uint64_t frames_sent() const { return frames_sent_; }
  std::uint64_t commands_received() const { return commands_received_; }
  std::uint64_t faults_received() const { return faults_received_; }
  std::uint16_t rate_hz() const { return rate_hz_; }
  std::uint8_t opr_mode() const { return opr_mode_; }
  // The calibration blob SET_CALIB wrote to sensor `id`, if any since boot.
  std::optional<CalibData> calibration(std::size_t id) const;
  bool WaitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout) const;

 private:
  void Run();
  void Cycle(Clock::time_point now);                             // with mutex_ held
  void Handle(const Frame& frame);                               // with mutex_ held
  void SendFrame(const Message& message, std::uint64_t hub_us);  // with mutex_ held
  std::uint64_t HubMicros(Clock::time_point now) const;

  Transport transport_;
  std::unique_ptr<serial::PseudoTerminal> pty_;
  int udp_fd_ = -1;
  int udp_port_ = 0;
  int host_port_ = 0;
  int stop_fd_ = -1;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::array<std::unique_ptr<SensorSource>, kSensorCount> sources_;
  FrameObserver frame_observer_;
  std::array<SensorEntry, kSensorCount> last_{};
  std::array<bool, kSensorCount> missing_{};
  std::array<bool, kSensorCount> stuck_{};
  std::array<int, kSensorCount> bus_errors_{};
  std::array<std::optional<CalibData>, kSensorCount> calibration_{};
  std::array<std::uint16_t, kBuses> bus_error_counts_{};
  StreamReceiver receiver_{Sender::kHost};
  Clock::time_point booted_ = Clock::now();
  Clock::time_point next_cycle_ = Clock::now();
  Clock::time_point next_status_ = Clock::now();
  std::uint16_t tx_seq_ = 0;
  std::uint32_t sample_counter_ = 0;
  std::uint16_t mask_ = kAllSensors;
  int damage_next_ = 0;

  std::atomic<std::uint16_t> rate_hz_{100};
  std::atomic<std::uint8_t> opr_mode_{kModeNdof};
  std::atomic<bool> silent_{false};
  std::atomic<std::uint64_t> frames_sent_{0}, commands_received_{0}, faults_received_{0};
  std::thread thread_;
};

}  // namespace plexus::hand::hub
