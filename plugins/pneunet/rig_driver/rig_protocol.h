// File: pneunet/rig_driver/rig_protocol.h
//
// The serial line protocol between the host and the PneuNet rig's Arduino Mega (PROTOCOL.md is
// the specification; firmware/pneunet_rig/pneunet_rig.ino is the board's side): ASCII lines
//
//   board -> host   $S,<seq>,<board_ms>,<adc>,<duty_permille>*HH   a flex sensor reading
//                   $H,<firmware>,<reset_cause>*HH                 hello, after every reset
//   host -> board   $D,<seq>,<duty_permille>*HH                    a valve duty command
//
// where HH is the XOR of the bytes between '$' and '*' in two hex digits. This file holds what
// both sides need: the encoder, a framer that turns a byte stream into frames and faults (each
// named by its byte offset in the stream), the reading sequence check, and the voltage divider
// that turns the sensor's ADC code into ohms. No threads, no I/O: the driver and the simulated
// board feed it bytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "common/serial/sequence_tracker.h"

namespace plexus::pneunet::rig {

// Longest line, from '$' to the last checksum digit (the terminator "\n" or "\r\n" not counted).
inline constexpr std::size_t kMaxLineLength = 64;
// The Mega's 10-bit ADC.
inline constexpr std::uint32_t kAdcMax = 1023;
// Duty cycles travel in permille of the PWM period.
inline constexpr std::uint32_t kDutyFullScale = 1000;
// The protocol version a board announces in its hello (PROTOCOL.md).
inline constexpr std::uint32_t kProtocolVersion = 1;

struct Reading {
  std::uint32_t seq = 0;            // counts readings from 0 after each reset, wraps at 2^32
  std::uint32_t board_ms = 0;       // the board's millis() at the conversion
  std::uint32_t adc = 0;            // 0 ... kAdcMax
  std::uint32_t duty_permille = 0;  // the duty the board applies now (0 after its watchdog)
  bool operator==(const Reading&) const = default;
};

struct Hello {
  std::uint32_t firmware = 0;  // the protocol version the firmware speaks
  // The AVR's MCUSR bits: 1 power-on, 2 external, 4 brown-out, 8 watchdog.
  std::uint32_t reset_cause = 0;
  bool operator==(const Hello&) const = default;
};

struct DutyCommand {
  std::uint32_t seq = 0;            // counts commands on the host, for traces
  std::uint32_t duty_permille = 0;  // 0 ... kDutyFullScale
  bool operator==(const DutyCommand&) const = default;
};

using Frame = std::variant<Reading, Hello, DutyCommand>;

// The line for `frame`, checksum and "\n" included.
std::string Encode(const Frame& frame);
// XOR of the bytes of `payload` (what lies between '$' and '*').
std::uint8_t Checksum(std::string_view payload);

enum class FaultKind {
  kGarbage,      // bytes outside any line
  kTruncated,    // a line cut short: a new '$' before its end, too long, or the link lost
  kBadChecksum,  // a complete line whose checksum does not match
  kMalformed,    // a complete line that does not parse (type, fields, ranges, no checksum)
};

// A damaged part of the stream, with the offset of its first byte since the stream started and
// one sentence that says what is wrong and quotes the bytes.
struct StreamFault {
  FaultKind kind = FaultKind::kGarbage;
  std::uint64_t offset = 0;
  std::uint64_t bytes = 0;  // how many bytes it discarded
  std::string message;      // "byte 17: bad checksum in \"$S,...*00\": the line gives 5A"
  bool operator==(const StreamFault&) const = default;
};

// A valid frame and the offset of its '$'.
struct ReceivedFrame {
  std::uint64_t offset = 0;
  Frame frame;
  bool operator==(const ReceivedFrame&) const = default;
};

using StreamEvent = std::variant<ReceivedFrame, StreamFault>;

// Which end of the link a framer is at: each accepts only the frames the other end sends.
enum class Receiver { kHost, kBoard };

// Splits a byte stream into lines and parses them. Every byte ends up in exactly one frame or
// one fault (but the "\r" and "\n" between lines, which are ignored), so a damaged line costs
// that line and nothing after it: the framer resynchronizes on the next '$'.
class LineFramer {
 public:
  explicit LineFramer(Receiver receiver) : receiver_(receiver) {}

  // Appends to `events` the frames and faults that `bytes` complete. A line may span calls; a
  // run of garbage is reported at the end of each call, so that no fault waits for more bytes.
  void Feed(std::string_view bytes, std::vector<StreamEvent>& events);
  // The link went away: reports a line it cut short, and starts a new stream at offset 0.
  void Restart(std::vector<StreamEvent>& events);
  // Bytes seen since the stream started.
  std::uint64_t offset() const { return offset_; }

 private:
  enum class State { kBetweenLines, kInLine };

  void EndGarbage(std::vector<StreamEvent>& events);
  void EndLine(std::vector<StreamEvent>& events);
  void ReportTruncated(const std::string& reason, std::vector<StreamEvent>& events);

  Receiver receiver_;
  State state_ = State::kBetweenLines;
  std::uint64_t offset_ = 0;
  std::uint64_t start_ = 0;  // offset of the line's '$', or of the garbage run's first byte
  std::string line_;         // the line so far, at most kMaxLineLength bytes
  std::string garbage_;      // the start of the current garbage run, for the message
  std::uint64_t garbage_bytes_ = 0;
};

// Checks that readings follow on from each other (their seq wraps at 2^32).
using SequenceTracker = serial::SequenceTracker<std::uint32_t>;

// The flex sensor's voltage divider: the sensor from `supply` to the ADC pin, `resistor` from
// the pin to ground, the ADC converting against `reference` (ADC = V_pin 1024 / V_ref, as the
// ATmega2560's datasheet).
struct Divider {
  double resistor = 47000.0;  // ohm
  double supply = 5.0;        // V
  double reference = 5.0;     // V
};

// The sensor's resistance for an ADC code, taking the middle of the code's voltage interval: 0
// (an open sensor) reads as about 2047 times the resistor, kAdcMax (a shorted one) as a few ohm.
// Pure arithmetic, for Step().
double AdcToOhms(std::uint32_t adc, const Divider& divider);
// The code the ADC gives for a sensor resistance; the inverse of AdcToOhms to within one code.
std::uint32_t OhmsToAdc(double ohms, const Divider& divider);

}  // namespace plexus::pneunet::rig
