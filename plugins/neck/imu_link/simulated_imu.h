// File: neck/imu_link/simulated_imu.h
//
// The neck's Arduino and MPU-9250 played on a pseudo-terminal, for tests of neck/ImuLink and for
// running graphs without the robot (neck_imu_sim): the driver opens slave_path() as it would
// /dev/ttyACM0, with real termios, and the board behaves as firmware/neck_imu does (PROTOCOL.md):
// silent while it calibrates, the banner, legacy replies to 'i', the switch to binary on HELLO
// with INFO and a SAMPLE stream, LEGACY back. What it reports comes from two functions of the
// time since boot, which a test or the simulator program sets. Faults on demand: garbage, a
// damaged or cut frame, lost samples, resets, silence, hang-ups.
//
// Example:
//   SimulatedImu board;
//   harness.Set("device", board.slave_path());
//   board.Boot(std::chrono::milliseconds(200));  // the banner 200 ms from now
//   board.WaitFor([&] { return board.samples_sent() >= 100; }, std::chrono::seconds(5));
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "common/serial/pseudo_terminal.h"
#include "neck/imu_link/imu_protocol.h"

namespace plexus::neck {

class SimulatedImu {
 public:
  using Clock = std::chrono::steady_clock;
  // What the board measures `t` seconds after its boot.
  using SampleSource = std::function<imu::Sample(double t)>;
  using AnglesSource = std::function<imu::LegacyReading(double t)>;

  // A fresh PTY; the board is powered but has not booted (it says nothing until Boot()). Throws
  // std::runtime_error when the system has no PTYs to give.
  SimulatedImu();
  ~SimulatedImu();
  SimulatedImu(const SimulatedImu&) = delete;
  SimulatedImu& operator=(const SimulatedImu&) = delete;

  const std::string& slave_path() const { return pty_.slave_path(); }

  // Sources for samples and legacy replies (default: at rest, flat; inclination 0).
  void set_sample_source(SampleSource source);
  void set_angles_source(AnglesSource source);

  // ---- Board -> host. ----
  // A reset: legacy mode, counters from 0, silent for `calibration` (the sketch's offset capture,
  // about 5 s on the real board; bytes from the host wait unread meanwhile), then the banner.
  void Boot(std::chrono::milliseconds calibration = std::chrono::milliseconds(0));
  void SendRaw(std::string_view bytes);
  // The next sample goes out with a wrong CRC.
  void DamageNextSample();
  // Only the first `bytes` bytes of the next sample go out, and then the board falls silent
  // until Speak(): as a board that reset in the middle of a frame, so that the host sees the link
  // go quiet inside it.
  void CutNextSample(std::size_t bytes = 10);
  // The next `count` samples are lost (their sequence numbers are used up).
  void SkipNextSamples(int count);
  // Every `every`th sample from now on goes out with a wrong CRC (0: none).
  void DamageEvery(int every);
  // Silent (no samples, no replies; it still reads) until Speak().
  void Silence();
  void Speak();
  // Closes the PTY: the host's reads fail as when the USB cable is pulled. For good.
  void Hangup();
  bool WaitUntilHostRead(std::chrono::milliseconds timeout) const {
    return pty_.WaitUntilHostRead(timeout);
  }

  // ---- What happened. ----
  bool binary_mode() const { return binary_; }
  std::uint64_t samples_sent() const { return samples_sent_; }
  std::uint64_t replies_sent() const { return replies_sent_; }
  std::uint64_t hellos_received() const { return hellos_received_; }
  std::uint64_t requests_received() const { return requests_received_; }
  // The host sent something before the banner (a host must wait for it).
  bool host_spoke_while_calibrating() const { return host_spoke_while_calibrating_; }
  // Faults the board's receiver found in what the host sent.
  std::uint64_t faults_received() const { return faults_received_; }
  // Waits up to `timeout` for `done` to hold, checking it whenever the board sent or received
  // something (and every 10 ms).
  bool WaitFor(const std::function<bool()>& done, std::chrono::milliseconds timeout) const;

 private:
  void Run();
  void Handle(const imu::StreamEvent& event, Clock::time_point now);
  void SendSample(Clock::time_point taken);                              // with mutex_ held
  void SendFrame(const imu::Message& message, std::uint32_t device_us);  // with mutex_ held
  std::uint32_t DeviceMicros(Clock::time_point now) const;
  double SecondsSinceBoot(Clock::time_point now) const;

  serial::PseudoTerminal pty_{"simulated IMU board"};

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  SampleSource sample_source_;
  AnglesSource angles_source_;
  imu::StreamReceiver receiver_{imu::Receiver::kBoard};
  Clock::time_point booted_ = Clock::now();
  std::optional<Clock::time_point> banner_at_;  // calibrating until then
  bool booted_once_ = false;
  std::uint16_t tx_seq_ = 0;
  int divider_ = 0;  // send every Nth of the 200 Hz samples; 0: none
  Clock::time_point next_sample_{};
  bool damage_next_ = false;
  std::size_t cut_next_ = 0;
  int skip_next_ = 0;
  int damage_every_ = 0;
  int since_damaged_ = 0;

  std::atomic<bool> binary_{false};
  std::atomic<bool> silent_{false};
  std::atomic<std::uint64_t> samples_sent_{0}, replies_sent_{0}, hellos_received_{0},
      requests_received_{0}, faults_received_{0};
  std::atomic<bool> host_spoke_while_calibrating_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace plexus::neck
