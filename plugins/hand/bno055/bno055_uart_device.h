// File: hand/bno055/bno055_uart_device.h
//
// The simulated BNO055 (bno055_model.h) behind the chip's UART receiver, as the Linux driver
// found it (README.md, "Simulated UART"): a command left incomplete for 30 ms is dropped with
// RECEIVE_CHARACTER_TIMEOUT; more than kMaxBackToBack bytes arriving back to back overflow it
// (BUS_OVER_RUN_ERROR, the rest of the burst dropped); a wrong start or command byte answers
// WRONG_START_BYTE, a length of 0 or over 128 MIN_/MAX_LENGTH_ERROR; a write that resets the
// chip, and anything sent while it boots, get no answer. Faults on demand for the driver's tests:
// garbage before a reply, a reply cut short, an error status instead, silence.
//
// Three ways to run it:
//   Bno055UartDevice  the receiver alone, fed bytes with their arrival times (no I/O);
//   SimulatedUartLine a ByteTransport to it in simulated time (deterministic driver tests);
//   PtyBno055         a thread serving it on a pseudo-terminal on the wall clock.
//
// Example:
//   PtyBno055 chip;                               // booted, CONFIG
//   serial::SerialPort port;  port.Open(chip.slave_path(), B115200);
//   chip.InjectFault(UartFault::kTruncate);         // the next reply is cut short
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "common/serial/pseudo_terminal.h"
#include "hand/bno055/bno055_model.h"
#include "hand/bno055/bno055_uart.h"

namespace plexus::hand::bno055 {

enum class UartFault {
  kNone,
  kGarbage,   // three bytes that start no reply, then the reply
  kTruncate,  // the first half of the reply only
  kStatus,    // EE <status> instead of the reply
  kSilence,   // no reply
};

class Bno055UartDevice {
 public:
  using Time = Bno055Model::Time;
  static constexpr Time kRxTimeout = std::chrono::milliseconds(30);
  // Bytes less than this apart arrive back to back (one byte takes 87 us at 115200 bps).
  static constexpr Time kBackToBackGap = std::chrono::milliseconds(1);
  static constexpr std::size_t kMaxBackToBack = 4;
  static constexpr std::string_view kGarbage = "\x5A\x00\xFF";

  explicit Bno055UartDevice(Bno055Model& model) : model_(model) { command_.reserve(140); }

  // `bytes` arriving back to back at `now`; replies are appended to `out`.
  void Receive(Time now, std::string_view bytes, std::string& out);
  // The line quiet until `now`: drops a command left incomplete for kRxTimeout.
  void Advance(Time now, std::string& out);

  // The next reply suffers `fault` (kStatus: `status` instead of the reply).
  void InjectFault(UartFault fault, std::uint8_t status = 0x02) {
    fault_ = fault;
    fault_status_ = status;
  }
  // Silent: no reply to anything until cleared.
  void set_silent(bool silent) { silent_ = silent; }
  std::uint64_t overruns() const { return overruns_; }

 private:
  void Reply(std::string_view reply, std::string& out);
  void StatusReply(UartStatus status, std::string& out);
  void Execute(Time now, std::string& out);
  void Drop();

  Bno055Model& model_;
  std::string command_;
  std::array<std::uint8_t, kMaxTransfer> data_{};
  Time last_byte_{Time::min() / 2};
  std::size_t burst_ = 0;        // bytes back to back since a pause or a complete command
  bool dropping_burst_ = false;  // after an error: the rest of the burst is ignored
  UartFault fault_ = UartFault::kNone;
  std::uint8_t fault_status_ = 0x02;
  bool silent_ = false;
  std::uint64_t overruns_ = 0;
};

// A ByteTransport to a simulated chip in simulated time: sending takes the bytes' time at
// 115200 bps, waiting steps the chip. `truth` is what its sensors feel.
class SimulatedUartLine final : public ByteTransport {
 public:
  using Time = Bno055Model::Time;
  static constexpr Time kByteTime = std::chrono::microseconds(87);

  explicit SimulatedUartLine(const ModelOptions& options = {});

  Status Send(std::string_view bytes) override;
  Status Receive(std::string& into, std::chrono::microseconds timeout) override;
  void Pause(std::chrono::microseconds duration) override { Until(now_ + duration); }
  std::size_t Discard() override;

  // Lets simulated time run to `t`, the chip stepped with `truth`.
  void Until(Time t);
  Time now() const { return now_; }
  Bno055Model& model() { return model_; }
  Bno055UartDevice& device() { return device_; }
  Truth truth;
  // Bytes the chip has sent and the host not read.
  std::string pending;

 private:
  Bno055Model model_;
  Bno055UartDevice device_;
  Time now_{0};
};

// The chip served on a pseudo-terminal by a thread of its own, on the wall clock (time = the
// steady clock). It starts booted, in CONFIG.
class PtyBno055 {
 public:
  explicit PtyBno055(const ModelOptions& options = {});
  ~PtyBno055();
  PtyBno055(const PtyBno055&) = delete;
  PtyBno055& operator=(const PtyBno055&) = delete;

  const std::string& slave_path() const { return pty_.slave_path(); }
  void set_truth(const Truth& truth);
  void InjectFault(UartFault fault, std::uint8_t status = 0x02);
  void set_silent(bool silent);
  // A power cycle now: deaf for 650 ms, then CONFIG with the defaults.
  void PowerCycle();
  // Bytes to the host, outside any reply (noise on the line).
  void SendRaw(std::string_view bytes) { pty_.Write(bytes); }
  // The model's state under the thread's lock.
  OperatingMode mode();
  CalibrationOffsets active_offsets();

 private:
  void Run();
  static Bno055Model::Time Now();

  serial::PseudoTerminal pty_;
  std::mutex mutex_;  // around model_, device_ and truth_
  Bno055Model model_;
  Bno055UartDevice device_;
  Truth truth_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace plexus::hand::bno055
