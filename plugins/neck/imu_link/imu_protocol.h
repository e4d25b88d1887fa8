// File: neck/imu_link/imu_protocol.h
//
// The serial protocol between the host and the neck's Arduino with its MPU-9250 (PROTOCOL.md is
// the specification; firmware/neck_imu/neck_imu.ino is the board's side). Two modes share the
// line:
//
//   legacy (the boot default, the soft-neck paper's):  board -> host "123\n" once calibrated,
//       host -> board 'i', board -> host "i<inclination>,o<orientation>\n" (degrees, 2 decimals)
//   binary ("NIMU v1"): COBS frames ended by 0x00, each  ver type flags seq(u16) device_us(u32)
//       payload crc16  little-endian, CRC-16/CCITT-FALSE over everything before it: HELLO (host
//       -> board, switches to binary and asks for INFO and a sample rate), INFO (board -> host:
//       WHO_AM_I values, magnetometer adjustment, rates), SAMPLE (board -> host: raw int16
//       accelerometer, gyroscope and magnetometer, scale codes, status bits), LEGACY (host ->
//       board: back to legacy mode).
//
// This file holds what both ends need: the encoders, a receiver that turns a byte stream of
// either mode into frames, legacy lines and faults (each named by its byte offset in the
// stream), the conversion of raw samples to SI units and the device clock's unwrapping. No
// threads, no I/O: the driver, the simulated board and the fuzz target feed it bytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace plexus::neck::imu {

// ---- Binary frames. ----

inline constexpr std::uint8_t kProtocolMajor = 1;
inline constexpr std::uint8_t kProtocolMinor = 0;
inline constexpr std::uint8_t kVersionByte = (kProtocolMajor << 4) | kProtocolMinor;
// ver, type, flags, seq (2), device_us (4).
inline constexpr std::size_t kHeaderSize = 9;
inline constexpr std::size_t kCrcSize = 2;
// The longest frame before COBS encoding, header and CRC included. COBS adds one code byte (a
// frame this short never needs a second), so an encoded frame's first byte is at most
// kMaxFrameSize + 1 = 41, below every character a legacy line starts with ('1', 'i'): that is
// how a receiver tells the two modes apart without being told.
inline constexpr std::size_t kMaxFrameSize = 40;
inline constexpr std::size_t kMaxEncodedSize = kMaxFrameSize + 1;
// A legacy line, its '\n' not counted ("i-179.99,o359.99" is 16).
inline constexpr std::size_t kMaxLineLength = 32;
// The banner the board prints once its offsets are captured.
inline constexpr std::string_view kBanner = "123";

enum class MessageType : std::uint8_t {
  kHello = 0x01,   // host -> board
  kInfo = 0x02,    // board -> host
  kSample = 0x03,  // board -> host
  kLegacy = 0x04,  // host -> board
};

// Host -> board: leave legacy mode (or stay binary), answer with INFO, then send SAMPLEs at
// `rate_hz` (0: none; the board rounds to a divisor of its 200 Hz output rate).
struct Hello {
  std::uint16_t rate_hz = 0;
  bool operator==(const Hello&) const = default;
};

// Board -> host, the answer to HELLO.
struct Info {
  std::uint16_t firmware = 0;             // the sketch's FIRMWARE_VERSION
  std::uint8_t mpu_who_am_i = 0;          // MPU-9250 WHO_AM_I (0x75): 0x71
  std::uint8_t mag_who_am_i = 0;          // AK8963 WIA (0x00): 0x48
  std::array<std::uint8_t, 3> mag_asa{};  // AK8963 sensitivity adjustment ASAX..ASAZ (fuse ROM)
  std::uint16_t output_rate_hz = 0;       // accelerometer/gyroscope output data rate: 200
  std::uint8_t mag_rate_hz = 0;           // magnetometer continuous mode: 100 (or 8)
  std::uint16_t stream_rate_hz = 0;       // SAMPLEs sent per second now
  std::uint8_t reset_cause = 0;           // the AVR's MCUSR at boot (1 power-on, 2 external)
  bool operator==(const Info&) const = default;
};

// Scale codes of SAMPLE.scales: bits 0-1 the accelerometer's full scale (2, 4, 8, 16 g), bits 2-3
// the gyroscope's (250, 500, 1000, 2000 deg/s), bit 4 the magnetometer's output (1: 16-bit,
// 0.15 uT/LSB; 0: 14-bit, 0.6 uT/LSB).
inline constexpr std::uint8_t kScaleMag16Bit = 0x10;
// SAMPLE.status bits.
inline constexpr std::uint8_t kStatusMagNew = 0x01;       // mag holds a reading new since the last
inline constexpr std::uint8_t kStatusMagOverflow = 0x02;  // the AK8963 flagged it (HOFL)
inline constexpr std::uint8_t kStatusI2cError = 0x04;     // a bus transfer failed; data not new
inline constexpr std::uint8_t kStatusLate = 0x08;         // the loop missed an output sample

// Board -> host: one raw 9-axis sample, as the registers give it.
struct Sample {
  std::array<std::int16_t, 3> accel{};  // ACCEL_XOUT..ZOUT, MPU-9250 axes
  std::array<std::int16_t, 3> gyro{};   // GYRO_XOUT..ZOUT, MPU-9250 axes
  std::array<std::int16_t, 3> mag{};    // HX..HZ, the AK8963's own axes (not yet adjusted)
  std::uint8_t scales = kScaleMag16Bit;
  std::uint8_t status = 0;
  bool operator==(const Sample&) const = default;
};

// Host -> board: back to legacy mode (the board prints no banner: its offsets are kept).
struct Legacy {
  bool operator==(const Legacy&) const = default;
};

using Message = std::variant<Hello, Info, Sample, Legacy>;

struct Frame {
  std::uint8_t flags = 0;       // reserved, 0
  std::uint16_t seq = 0;        // per direction, from 0 at each switch to binary; wraps
  std::uint32_t device_us = 0;  // the sender's micros() when it made the frame (the host sends 0)
  Message message;
  bool operator==(const Frame&) const = default;
};

// CRC-16/CCITT-FALSE: polynomial 0x1021, initial 0xFFFF, no reflection, no final XOR
// ("123456789" gives 0x29B1).
std::uint16_t Crc16(std::string_view bytes);
// The frame on the wire: COBS of header, payload and CRC, then the 0x00 delimiter. A non-zero
// `crc_error` is XORed into the CRC, to play a frame damaged on the way (simulated board).
std::string Encode(const Frame& frame, std::uint16_t crc_error = 0);
// What a host sends to switch a legacy board to binary: a 0x00 (so that the frame cannot run on
// from earlier bytes) and then the HELLO frame with its delimiter.
std::string EncodeSwitchToBinary(std::uint16_t rate_hz, std::uint16_t seq);

// ---- Legacy lines. ----

struct LegacyReading {
  double inclination = 0.0;  // deg
  double orientation = 0.0;  // deg
  bool operator==(const LegacyReading&) const = default;
};
// "i<inclination>,o<orientation>\n" with 2 decimals, as the board's Serial.print writes them
// (C's rounding here; used by the simulated board).
std::string EncodeLegacyReply(const LegacyReading& reading);

// ---- Receiving. ----

enum class FaultKind {
  kGarbage,      // bytes outside any frame or line
  kTruncated,    // a frame or line cut short: the link went quiet or was lost in it
  kBadChecksum,  // a complete frame whose CRC does not match
  kMalformed,    // a complete frame or line that does not decode (COBS, length, type, version,
                 // fields)
};

// A damaged part of the stream: the offset of its first byte since the stream started, how many
// bytes it discarded and one sentence that says what is wrong and quotes the bytes.
struct StreamFault {
  FaultKind kind = FaultKind::kGarbage;
  std::uint64_t offset = 0;
  std::uint64_t bytes = 0;
  std::string message;  // "byte 40: bad checksum in frame 03 10 03 ...: computed 1A2B, sent 0000"
  bool operator==(const StreamFault&) const = default;
};

struct ReceivedFrame {
  std::uint64_t offset = 0;
  Frame frame;
  bool operator==(const ReceivedFrame&) const = default;
};
struct ReceivedBanner {
  std::uint64_t offset = 0;
  bool operator==(const ReceivedBanner&) const = default;
};
struct ReceivedReading {
  std::uint64_t offset = 0;
  LegacyReading reading;
  bool operator==(const ReceivedReading&) const = default;
};

// On the board's end: a legacy request, the byte 'i'.
struct ReceivedRequest {
  std::uint64_t offset = 0;
  bool operator==(const ReceivedRequest&) const = default;
};

using StreamEvent =
    std::variant<ReceivedFrame, ReceivedBanner, ReceivedReading, ReceivedRequest, StreamFault>;

// Which end of the link a receiver is at: each accepts only the frames the other end sends.
enum class Receiver { kHost, kBoard };

// Splits a byte stream of either mode into frames, legacy lines and faults. Outside a frame or
// line, 0x00, '\r' and '\n' are ignored; a byte of 0x01 ... kMaxEncodedSize starts a frame,
// which runs to its 0x00; any other starts a line, which runs to its '\n'. Every other byte
// lands in exactly one event, so a damaged frame costs that frame and nothing after it. The
// board's end takes no lines: there a byte 'i' outside a frame is a request and any other such
// byte is ignored, as the lab's sketch does.
class StreamReceiver {
 public:
  explicit StreamReceiver(Receiver receiver) : receiver_(receiver) {}

  // Appends to `events` what `bytes` complete. A frame or line may span calls.
  void Feed(std::string_view bytes, std::vector<StreamEvent>& events);
  // The link has been quiet longer than a frame takes: a frame or line in progress was cut short
  // (a board that reset in the middle of one).
  void Gap(std::vector<StreamEvent>& events);
  // The link went away: reports what it cut short and starts a new stream at offset 0.
  void Restart(std::vector<StreamEvent>& events);
  // Bytes seen since the stream started.
  std::uint64_t offset() const { return offset_; }
  // A frame, line or garbage run is in progress.
  bool pending() const { return state_ != State::kIdle; }

 private:
  enum class State { kIdle, kFrame, kLine };

  void EndFrame(std::vector<StreamEvent>& events);
  void EndLine(std::vector<StreamEvent>& events);
  void Cut(const char* why, std::vector<StreamEvent>& events);
  void Fault(FaultKind kind, std::string message, std::vector<StreamEvent>& events);

  Receiver receiver_;
  State state_ = State::kIdle;
  std::uint64_t offset_ = 0;
  std::uint64_t start_ = 0;  // offset of the current frame's, line's or garbage run's first byte
  std::string pending_;      // its first bytes (kKeptBytes of them at most)
  std::uint64_t pending_bytes_ = 0;
};

// ---- Host side: units and time. ----

// How the AK8963's axes map to the MPU-9250's accelerometer/gyroscope axes.
enum class MagAxes {
  kBodyFrame,       // (my, mx, -mz): the datasheet's axes; the right-handed body frame
  kSparkfunLegacy,  // (my, mx, mz): what the SparkFun example and the lab's sketch pass
};

// One sample in SI units in the accelerometer/gyroscope frame.
struct SiSample {
  std::array<double, 3> specific_force{};    // m/s^2
  std::array<double, 3> angular_velocity{};  // rad/s
  std::array<double, 3> magnetic_field{};    // uT, sensitivity-adjusted, mapped by MagAxes
  bool magnetic_field_new = false;
};
inline constexpr double kStandardGravity = 9.80665;  // m/s^2 per g
SiSample ToSi(const Sample& sample, const std::array<std::uint8_t, 3>& mag_asa, MagAxes axes);

// The board's micros() (a 32-bit counter that wraps every 71.6 minutes) on the host's clock:
// unwrapped, and offset by the smallest arrival delay seen, which is allowed to grow by
// kDriftAllowance of the elapsed time so that a board whose clock runs slow (a ceramic resonator
// is good to 0.5 %) is followed too.
class DeviceClock {
 public:
  static constexpr double kDriftAllowance = 0.005;

  // The host time (ns, any epoch) at which the board made a frame stamped `device_us` that
  // arrived at `arrival_ns`: never after its arrival.
  std::int64_t ToHost(std::uint32_t device_us, std::int64_t arrival_ns);
  // A new board or a reset board: forget the offset and the unwrapping.
  void Restart() { started_ = false; }

 private:
  bool started_ = false;
  std::uint32_t last_us_ = 0;
  std::int64_t unwrapped_us_ = 0;
  std::int64_t offset_ns_ = 0;     // host ns minus device ns, the smallest seen (with drift)
  std::int64_t offset_at_us_ = 0;  // the device time it was last lowered or grown at
};

}  // namespace plexus::neck::imu
