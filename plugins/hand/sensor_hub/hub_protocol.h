// File: hand/sensor_hub/hub_protocol.h
//
// HHP v1, the protocol between the hand's sensor hub (eleven BNO055) and the host (PROTOCOL.md
// is the specification; firmware/hand_hub/hand_hub.ino is the hub's side). A frame, all fields
// little-endian:
//
//   magic 0xB5, version (major << 4 | minor), msg_type, flags, seq u16, payload_len u16,
//   hub_time_us u64, payload, crc32c u32 (CRC-32C over everything before it)
//
// over a serial line COBS-encoded and ended by 0x00, over UDP one frame per datagram as it is.
// Hub -> host: IMU_FRAME (every sensor's raw registers), HUB_STATUS, CALIB_BLOB, ACK; host ->
// hub: SET_MODE, GET_CALIB, SET_CALIB, RESET, SYNC, each answered by an ACK.
//
// This file holds what both ends need: the encoders, DecodeFrame (one frame; each malformed one
// an error naming its byte offset and field), the serial receiver that cuts a byte stream into
// frames and faults, and the raw-to-SI scaling. No threads, no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "hand/layout/hand_layout.h"

namespace plexus::hand::hub {

inline constexpr std::uint8_t kMagic = 0xB5;
inline constexpr std::uint8_t kProtocolMajor = 1;
inline constexpr std::uint8_t kProtocolMinor = 0;
inline constexpr std::uint8_t kVersionByte = (kProtocolMajor << 4) | kProtocolMinor;
// magic, version, msg_type, flags, seq (2), payload_len (2), hub_time_us (8).
inline constexpr std::size_t kHeaderSize = 16;
inline constexpr std::size_t kCrcSize = 4;
// The longest payload a receiver takes (HUB_STATUS with 8 buses and 11 sensors is 296).
inline constexpr std::size_t kMaxPayload = 512;
inline constexpr std::size_t kMaxFrameSize = kHeaderSize + kMaxPayload + kCrcSize;
// SET_MODE, RESET and IMU_FRAME masks: bit i is sensor i of the layout.
inline constexpr std::uint16_t kAllSensors = (1u << kSensorCount) - 1;
inline constexpr std::size_t kMaxBuses = 8;

enum class MessageType : std::uint8_t {
  kImuFrame = 0x01,   // hub -> host
  kHubStatus = 0x02,  // hub -> host
  kSetMode = 0x10,    // host -> hub
  kGetCalib = 0x11,   // host -> hub
  kCalibBlob = 0x12,  // hub -> host, the answer to GET_CALIB
  kSetCalib = 0x13,   // host -> hub
  kReset = 0x16,      // host -> hub
  kSync = 0x17,       // host -> hub
  kAck = 0x7F,        // hub -> host, the answer to every command
};
const char* TypeName(MessageType type);

// SensorEntry.status bits.
inline constexpr std::uint8_t kStatusPresent = 0x01;   // the sensor answered at boot/reset
inline constexpr std::uint8_t kStatusBusError = 0x02;  // its read failed this cycle: data old
inline constexpr std::uint8_t kStatusStale = 0x04;     // no new data since the last frame
inline constexpr std::uint8_t kStatusMagNew = 0x08;    // mag changed since the last frame
inline constexpr std::uint8_t kStatusFusion = 0x10;    // a fusion mode: quat holds its output

// One sensor's registers as the BNO055 gives them (datasheet 4.3: ACC_DATA 0x08, MAG_DATA 0x0E,
// GYR_DATA 0x14, QUA_DATA 0x20, CALIB_STAT 0x35, SYS_STATUS 0x39), in the sensor's own axes.
struct SensorEntry {
  std::uint8_t sensor_id = 0;  // the layout's id: 0 palm ... 10 little_upper
  std::uint8_t status = 0;
  std::uint8_t calib_stat = 0;  // sys << 6 | gyr << 4 | acc << 2 | mag, each 0 ... 3
  std::uint8_t sys_status = 0;
  std::array<std::int16_t, 3> acc{};
  std::array<std::int16_t, 3> gyr{};
  std::array<std::int16_t, 3> mag{};
  std::array<std::int16_t, 4> quat{};  // w, x, y, z; 0 outside fusion modes
  std::int16_t dt_us = 0;              // when the sensor was read minus the frame's hub_time_us
  bool operator==(const SensorEntry&) const = default;
};
inline constexpr std::size_t kEntrySize = 32;

// Hub -> host, every cycle: the sensors of the SET_MODE mask, in any order, each once.
struct ImuFrame {
  std::uint32_t sample_counter = 0;  // cycles since boot (counts cycles the link dropped too)
  std::uint8_t count = 0;
  std::array<SensorEntry, kSensorCount> entries{};  // [0, count)
  bool operator==(const ImuFrame& other) const;
};

struct BusCounters {
  std::uint16_t errors = 0;  // transfers that failed (timeouts, arbitration), since boot
  std::uint16_t nacks = 0;   // addresses not acknowledged, since boot
  bool operator==(const BusCounters&) const = default;
};
using Uid = std::array<std::uint8_t, 16>;  // BNO055 UNIQUE_ID, page 1, 0x50 ... 0x5F
struct SensorInfo {
  std::uint8_t sensor_id = 0;
  std::uint8_t chip_id = 0;    // CHIP_ID 0x00: 0xA0 for a BNO055; 0 when absent
  std::uint16_t sw_rev = 0;    // SW_REV_ID 0x04 (LSB), 0x05 (MSB)
  std::uint8_t sys_err = 0;    // SYS_ERR 0x3A
  std::uint8_t st_result = 0;  // ST_RESULT 0x36: bits 0-3 acc, mag, gyr, MCU passed
  std::uint8_t bus = 0;        // which of the hub's buses it is on
  Uid uid{};
  bool operator==(const SensorInfo&) const = default;
};
inline constexpr std::size_t kSensorInfoSize = 23;

// Hub -> host, once a second and after a reset.
struct HubStatus {
  std::uint16_t firmware = 0;
  std::uint16_t cycle_us = 0;    // the last read cycle's length
  std::uint8_t reset_cause = 0;  // the MCU's (AVR: MCUSR; 0 unknown)
  std::uint8_t bus_count = 0;
  std::array<BusCounters, kMaxBuses> buses{};  // [0, bus_count)
  std::uint8_t sensor_count = 0;
  std::array<SensorInfo, kSensorCount> sensors{};  // [0, sensor_count)
  bool operator==(const HubStatus& other) const;
};

// BNO055 OPR_MODE values (datasheet table 3-5).
inline constexpr std::uint8_t kModeConfig = 0x00;
inline constexpr std::uint8_t kModeAmg = 0x07;
inline constexpr std::uint8_t kModeImu = 0x08;
inline constexpr std::uint8_t kModeNdof = 0x0C;
inline constexpr std::uint8_t kMaxOprMode = 0x0C;
inline constexpr std::uint16_t kMaxRateHz = 200;

struct SetMode {
  std::uint16_t sensor_mask = kAllSensors;
  std::uint8_t opr_mode = kModeNdof;
  std::uint16_t rate_hz = 100;  // IMU_FRAMEs per second, 1 ... kMaxRateHz
  bool operator==(const SetMode&) const = default;
};
struct GetCalib {
  std::uint8_t sensor_id = 0;
  bool operator==(const GetCalib&) const = default;
};
// The 22 bytes of ACC_OFFSET_X_LSB (0x55) ... MAG_RADIUS_MSB (0x6A), read and written in CONFIG.
using CalibData = std::array<std::uint8_t, 22>;
struct CalibBlob {
  std::uint8_t sensor_id = 0;
  Uid uid{};
  CalibData data{};
  bool operator==(const CalibBlob&) const = default;
};
// The hub writes `data` only if the sensor in slot `sensor_id` has `uid` (else kWrongSensor):
// a blob never lands on another chip after the sensors were rewired.
struct SetCalib {
  std::uint8_t sensor_id = 0;
  Uid uid{};
  CalibData data{};
  bool operator==(const SetCalib&) const = default;
};
struct Reset {
  std::uint16_t sensor_mask = kAllSensors;  // at least one
  bool operator==(const Reset&) const = default;
};
// The hub answers at once; its ACK's hub_time_us is when SYNC arrived, echo its host_time_ns.
struct Sync {
  std::uint64_t host_time_ns = 0;
  bool operator==(const Sync&) const = default;
};

enum class AckStatus : std::uint8_t {
  kOk = 0,
  kBadArgument = 1,  // a field the hub cannot do (a rate it does not support)
  kAbsent = 2,       // a sensor named is not present
  kBusError = 3,     // the sensor did not answer the transfer
  kWrongSensor = 4,  // SET_CALIB: the slot holds a sensor with another uid
  kBusy = 5,         // the hub is still doing an earlier command
};
inline constexpr std::uint8_t kMaxAckStatus = 5;
const char* StatusName(AckStatus status);

struct Ack {
  MessageType command = MessageType::kSetMode;
  std::uint16_t command_seq = 0;  // the command frame's seq
  AckStatus status = AckStatus::kOk;
  std::uint64_t echo = 0;  // SYNC: its host_time_ns; 0 otherwise
  bool operator==(const Ack&) const = default;
};

using Message =
    std::variant<ImuFrame, HubStatus, SetMode, GetCalib, CalibBlob, SetCalib, Reset, Sync, Ack>;
MessageType TypeOf(const Message& message);

struct Frame {
  std::uint8_t flags = 0;  // reserved: sent 0, not read
  std::uint16_t seq = 0;   // per direction, from 0 at the hub's boot (the host's: at its connect)
  std::uint64_t hub_time_us = 0;  // the hub's clock at the frame's assembly; the host sends 0
  Message message;
  bool operator==(const Frame&) const = default;
};

// The frame as a datagram: header, payload, CRC. A non-zero `crc_error` is XORed into the CRC,
// to play a frame damaged on the way (the simulated hub).
std::string EncodeRaw(const Frame& frame, std::uint32_t crc_error = 0);
// The frame on a serial line: COBS of EncodeRaw, then 0x00.
std::string EncodeSerial(const Frame& frame, std::uint32_t crc_error = 0);

// ---- Receiving. ----

enum class FaultKind {
  kGarbage,      // bytes outside any frame (serial)
  kTruncated,    // a frame cut short: the link went quiet or was lost in it
  kBadChecksum,  // a complete frame whose CRC does not match
  kMalformed,    // a complete frame that does not decode (COBS, size, magic, version, type, field)
};

// Which end sent the frames a receiver takes: each end accepts only the other's.
enum class Sender { kHub, kHost };

struct DecodeError {
  FaultKind kind = FaultKind::kMalformed;
  std::size_t offset = 0;  // of the offending field in the frame (before COBS)
  std::string field;       // "entries[3].sensor_id"
  std::string message;     // "frame byte 24 (entries[0].sensor_id): sensor id 11; ..."
};
struct Decoded {
  bool ok = false;
  Frame frame;        // when ok
  DecodeError error;  // when not
};
// One frame (a datagram, or a serial frame after COBS) from `sender`.
Decoded DecodeFrame(std::string_view raw, Sender sender);

// A damaged part of a serial stream: the offset of its first byte since the stream started,
// how many bytes it discarded, one sentence starting "byte OFFSET: ".
struct StreamFault {
  FaultKind kind = FaultKind::kGarbage;
  std::uint64_t offset = 0;
  std::uint64_t bytes = 0;
  std::string message;
  bool operator==(const StreamFault&) const = default;
};
struct ReceivedFrame {
  std::uint64_t offset = 0;
  Frame frame;
  bool operator==(const ReceivedFrame&) const = default;
};
using StreamEvent = std::variant<ReceivedFrame, StreamFault>;

// Cuts a serial byte stream into frames at each 0x00 (0x00s between frames are ignored). Every
// other byte lands in exactly one event, so a damaged frame costs that frame and nothing after.
class StreamReceiver {
 public:
  explicit StreamReceiver(Sender sender) : sender_(sender) {}
  // Appends to `events` what `bytes` complete; a frame may span calls.
  void Feed(std::string_view bytes, std::vector<StreamEvent>& events);
  // The link was quiet longer than a frame takes: a frame in progress was cut short.
  void Gap(std::vector<StreamEvent>& events);
  // The link went away: reports what it cut short and starts a new stream at offset 0.
  void Restart(std::vector<StreamEvent>& events);
  std::uint64_t offset() const { return offset_; }
  bool pending() const { return !pending_.empty() || pending_bytes_ > 0; }

 private:
  void End(std::vector<StreamEvent>& events);
  void Cut(const char* why, std::vector<StreamEvent>& events);

  Sender sender_;
  std::uint64_t offset_ = 0;
  std::uint64_t start_ = 0;  // the current frame's first byte
  std::string pending_;      // its bytes (while they fit an encoded frame)
  std::uint64_t pending_bytes_ = 0;
};

// ---- Host side: units. ----

// The BNO055's output scaling with UNIT_SEL 0x00 (datasheet 3.6.4: acceleration m/s^2,
// angular rate dps, magnetic field uT; 3.6.5.5: quaternion 2^14 LSB per unit).
struct SiReading {
  std::array<double, 3> specific_force{};    // m/s^2
  std::array<double, 3> angular_velocity{};  // rad/s
  std::array<double, 3> magnetic_field{};    // uT
  std::array<double, 4> orientation{};       // w, x, y, z, as the chip gives it (~unit)
};
SiReading ToSi(const SensorEntry& entry);
// CALIB_STAT split: system, gyroscope, accelerometer, magnetometer, each 0 ... 3 (fully
// calibrated: kCalibrated).
inline constexpr std::uint8_t kCalibrated = 3;
struct CalibStat {
  std::uint8_t system = 0, gyroscope = 0, accelerometer = 0, magnetometer = 0;
};
constexpr CalibStat SplitCalibStat(std::uint8_t value) {
  return {static_cast<std::uint8_t>(value >> 6), static_cast<std::uint8_t>((value >> 4) & 3),
          static_cast<std::uint8_t>((value >> 2) & 3), static_cast<std::uint8_t>(value & 3)};
}

}  // namespace plexus::hand::hub
