// File: pneunet/rig_driver/simulated_board.h
//
// The rig's Arduino Mega played on a pseudo-terminal, for tests of pneunet/RigDriver and of graphs
// that use it: the driver opens slave_path() as it would /dev/ttyACM0, with real termios, and the
// board behaves as firmware/pneunet_rig does (PROTOCOL.md): a hello after reset, readings with
// sequence numbers, duty commands applied and reported back, and the watchdog that closes the
// valve when commands stop. Tests script it (readings on demand or streamed, raw bytes, silence,
// resets, hang-ups) and look at what the host sent and when.
//
// Example:
//   SimulatedBoard board;
//   harness.Set("device", board.slave_path());
//   board.StartStreaming(std::chrono::milliseconds(10));
//   auto command = board.WaitForCommand([](const auto& c) { return c.duty_permille == 500; },
//                                       std::chrono::seconds(2));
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
#include <vector>

#include "common/serial/pseudo_terminal.h"
#include "pneunet/rig_driver/rig_protocol.h"

namespace plexus::pneunet {

class SimulatedBoard {
 public:
  using Clock = std::chrono::steady_clock;

  // A duty command as the board received it.
  struct Command {
    Clock::time_point received;
    std::uint32_t seq = 0;
    std::uint32_t duty_permille = 0;
  };

  // Opens a fresh PTY, raw like a USB serial line; the board is powered but sends nothing until
  // told to. `watchdog`: how long without a valid command before the board closes the valve (the
  // firmware's WATCHDOG_MS). Throws std::runtime_error when the system has no PTYs to give.
  explicit SimulatedBoard(std::chrono::milliseconds watchdog = std::chrono::milliseconds(500));
  ~SimulatedBoard();
  SimulatedBoard(const SimulatedBoard&) = delete;
  SimulatedBoard& operator=(const SimulatedBoard&) = delete;

  // The serial device the host opens (/dev/pts/N).
  const std::string& slave_path() const { return pty_.slave_path(); }

  // ---- Board -> host. ----
  // As after a reset: the sequence starts again at 0, the valve is closed, then the hello.
  void Reset(std::uint32_t reset_cause = 0x02);
  // One reading of `adc` with the next sequence number.
  void SendReading(std::uint32_t adc);
  // The same, damaged on the way (a wrong checksum): the host loses it and sees a gap after it.
  void SendDamagedReading(std::uint32_t adc);
  // Bytes as they are, to play a damaged line.
  void SendRaw(std::string_view bytes);
  // A reading of adc() every `period` from a thread of the board's own, until StopStreaming().
  void StartStreaming(std::chrono::milliseconds period);
  // The board falls silent (it still receives).
  void StopStreaming();
  void set_adc(std::uint32_t adc) { adc_ = adc; }
  std::uint32_t adc() const { return adc_; }
  // Closes the PTY's master: the host's reads fail as when a USB cable is pulled.
  void Hangup();
  // Waits up to `timeout` until the host has read every byte sent so far (true), or gives up
  // (false): bytes still unread when the master closes are lost with it, as a UART's are.
  bool WaitUntilHostRead(std::chrono::milliseconds timeout) const {
    return pty_.WaitUntilHostRead(timeout);
  }

  // ---- Host -> board. ----
  std::vector<Command> Commands() const;
  // The first command received at or after `since` for which `match` holds, waiting up to
  // `timeout` for it.
  std::optional<Command> WaitForCommand(const std::function<bool(const Command&)>& match,
                                        std::chrono::milliseconds timeout,
                                        Clock::time_point since = {}) const;
  // The duty the board applies now: the newest command's, or 0 after the watchdog fired.
  std::uint32_t applied_duty_permille() const;
  // Faults the board's framer found in what the host sent.
  std::uint64_t faults_received() const { return faults_received_; }

 private:
  void Run();
  void SendReadingLine(std::uint32_t adc, bool damaged);
  std::uint32_t AppliedDuty(Clock::time_point now) const;  // with mutex_ held

  std::chrono::milliseconds watchdog_;
  serial::PseudoTerminal pty_{"simulated board"};

  mutable std::mutex mutex_;
  mutable std::condition_variable command_arrived_;
  std::vector<Command> commands_;
  rig::LineFramer framer_{rig::Receiver::kBoard};
  std::uint32_t seq_ = 0;
  Clock::time_point started_ = Clock::now();  // millis() counts from here
  std::optional<Clock::time_point> last_command_;
  std::uint32_t commanded_permille_ = 0;

  std::atomic<std::uint32_t> adc_{512};
  std::atomic<std::int64_t> stream_period_ms_{0};  // 0: silent
  std::atomic<std::uint64_t> faults_received_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace plexus::pneunet
