// File: hand/bno055/bno055_uart.h
//
// The BNO055's UART protocol (datasheet §4.7, application note BST-BNO055-AN012; README.md,
// "UART protocol"): the host writes  AA 00 <reg> <len> <data>  and the chip answers  EE <status>;
// the host reads with  AA 01 <reg> <len>  and the chip answers  BB <len> <data>  or  EE <status>.
// Every status but 01 (WRITE_SUCCESS) is a failure with a name. This file holds the codec (the
// commands, a parser of one reply that names the byte offset of anything malformed) and the
// transaction engine over a byte transport, with the Linux driver's workarounds for the chip's
// fragile receiver: a command goes out in 2-byte chunks with pauses, replies have a response and
// an inter-byte timeout, and failed transactions are retried.
//
// Example:
//   serial::SerialPort port;  port.Open("/dev/ttyUSB0", B115200);
//   FdTransport transport(port.fd());
//   UartBus bus(transport);
//   std::array<std::uint8_t, 1> chip_id{};
//   if (Status read = bus.Read(kChipId, chip_id); !read.ok()) ...
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "plexus/status.h"

namespace plexus::hand::bno055 {

inline constexpr std::uint8_t kStartByte = 0xAA;
inline constexpr std::uint8_t kWriteCommand = 0x00;
inline constexpr std::uint8_t kReadCommand = 0x01;
inline constexpr std::uint8_t kReadResponse = 0xBB;
inline constexpr std::uint8_t kStatusResponse = 0xEE;
inline constexpr std::size_t kMaxTransfer = 128;  // bytes per read or write

enum class UartStatus : std::uint8_t {
  kWriteSuccess = 0x01,
  kReadFail = 0x02,
  kWriteFail = 0x03,
  kRegmapInvalidAddress = 0x04,
  kRegmapWriteDisabled = 0x05,
  kWrongStartByte = 0x06,
  kBusOverRunError = 0x07,
  kMaxLengthError = 0x08,
  kMinLengthError = 0x09,
  kReceiveCharacterTimeout = 0x0A,
};
// "BUS_OVER_RUN_ERROR" ...; "unknown status 0x0B" for codes the datasheet does not list.
std::string UartStatusName(std::uint8_t status);
// The statuses a repeated command can cure: those of the chip's receiver and its busy moments
// (READ_FAIL, WRITE_FAIL, WRONG_START_BYTE, BUS_OVER_RUN_ERROR, RECEIVE_CHARACTER_TIMEOUT); a bad
// address, a register not writable now or a bad length would fail again.
bool IsRetriable(std::uint8_t status);

// The commands on the wire. `data` and `length` must be 1 ... kMaxTransfer.
std::string EncodeWrite(std::uint8_t reg, std::span<const std::uint8_t> data);
std::string EncodeRead(std::uint8_t reg, std::uint8_t length);

// ---- One reply. ----
enum class ReplyFault {
  kNone,
  kGarbage,    // a first byte that starts no reply
  kMalformed,  // a reply that does not answer the command (length, kind)
  kStatus,     // EE with a failure status
  kTruncated,  // the line went quiet before the reply was complete
  kTimeout,    // no reply at all
};
struct ParsedReply {
  enum class State { kIncomplete, kComplete, kFailed } state = State::kIncomplete;
  std::size_t consumed = 0;  // bytes of the reply (complete or failed)
  ReplyFault fault = ReplyFault::kNone;
  std::uint8_t status = 0;  // the status byte, when there is one
  std::size_t offset = 0;   // of the offending byte, when failed
  std::string message;      // "byte 1: length 5 where 6 were asked", when failed
};
// Parses the bytes received so far in answer to a read of `read_length` bytes (0: to a write).
// A read's data are bytes [2, 2 + read_length) once complete.
ParsedReply ParseReply(std::string_view bytes, std::size_t read_length);

// ---- Transport and engine. ----
// The bytes of a serial line, as the engine sees them; tests give it a simulated chip in
// simulated time.
class ByteTransport {
 public:
  virtual ~ByteTransport() = default;
  // Sends `bytes` now; an error when the line is gone.
  virtual Status Send(std::string_view bytes) = 0;
  // Waits at most `timeout` for bytes and appends those that came (none at a timeout); an error
  // when the line is gone.
  virtual Status Receive(std::string& into, std::chrono::microseconds timeout) = 0;
  // Lets `duration` pass (the pause between chunks and before a retry).
  virtual void Pause(std::chrono::microseconds duration) = 0;
  // Drops what was received and not read; returns how many bytes.
  virtual std::size_t Discard() = 0;
};

// A ByteTransport on a non-blocking descriptor (a SerialPort's, a PTY's) on the wall clock.
class FdTransport final : public ByteTransport {
 public:
  explicit FdTransport(int fd) : fd_(fd) {}
  // Another descriptor (the device opened again), for an engine that keeps its counts.
  void set_fd(int fd) { fd_ = fd; }
  Status Send(std::string_view bytes) override;
  Status Receive(std::string& into, std::chrono::microseconds timeout) override;
  void Pause(std::chrono::microseconds duration) override;
  std::size_t Discard() override;

 private:
  int fd_;
};

struct UartTiming {
  std::size_t chunk_size = 2;                            // 0: the whole command at once
  std::chrono::microseconds chunk_pause{2500};           // between chunks (Linux: 2-3 ms)
  std::chrono::microseconds response_timeout{100'000};   // command sent -> first byte
  std::chrono::microseconds inter_byte_timeout{20'000};  // within a reply
  std::chrono::microseconds retry_pause{5'000};          // after a failed attempt
  int attempts = 5;                                      // per transaction (Linux: 5)
};

// What the engine counted since it was made (one thread: the driver's).
struct UartCounts {
  std::uint64_t transactions = 0, attempts = 0, retries = 0, failures = 0;
  std::uint64_t timeouts = 0, truncated = 0, malformed = 0, garbage = 0;
  std::uint64_t bytes_discarded = 0;       // stale bytes before a command, garbage, trailing bytes
  std::array<std::uint64_t, 16> status{};  // failure replies by status code (index 0x0F: others)
};

class UartBus {
 public:
  explicit UartBus(ByteTransport& transport, const UartTiming& timing = {});

  // Reads out.size() (1 ... kMaxTransfer) registers from `reg` on the selected page. An error
  // names the transaction, the last attempt's fault with its byte offset and the attempts made.
  Status Read(std::uint8_t reg, std::span<std::uint8_t> out);
  // Writes data (1 ... kMaxTransfer bytes) from `reg`.
  Status Write(std::uint8_t reg, std::span<const std::uint8_t> data);
  // Sends a write the chip does not answer (SYS_TRIGGER.RST_SYS): no reply is waited for.
  Status WriteWithoutReply(std::uint8_t reg, std::span<const std::uint8_t> data);

  const UartCounts& counts() const { return counts_; }
  const UartTiming& timing() const { return timing_; }

 private:
  Status SendChunked(std::string_view command);
  // One attempt: the reply parsed, or a failed ParsedReply (kTimeout, kTruncated, ...).
  ParsedReply Attempt(std::string_view command, std::size_t read_length);
  Status Transact(std::string_view what, std::string_view command, std::size_t read_length);
  void Count(const ParsedReply& reply);

  ByteTransport& transport_;
  UartTiming timing_;
  UartCounts counts_;
  std::string received_;
};

}  // namespace plexus::hand::bno055
