// File: hand/valve_terminal/valve_protocol.h
//
// "PTP v1", the pressure-terminal protocol between the host and the hand's valve terminal over
// UDP (PROTOCOL.md is the specification): one message per datagram, little-endian,
//   header:   magic 'P' 'T', version 1, type, seq u32
//   SETPOINT  host -> terminal, every cycle: mode (SAFE vents, PRESSURE regulates), 12 setpoints
//   CONFIG    host -> terminal: per-channel clamps and slew limits, the terminal's watchdog
//   STATE     terminal -> host, every cycle: seq echo, terminal time, status bits, supply and
//             exhaust, 12 measured pressures, 12 active setpoints, the CONFIG in force
// Pressures on the wire are absolute pascal as float32 (as Festo's terminal takes them); the
// graph's are gauge (ToAbsolute/ToGauge). No threads, no I/O: the driver, the simulated terminal
// and the fuzz target call it on datagrams.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "hand/layout/hand_layout.h"

namespace plexus::hand::valve {

inline constexpr std::size_t kChannels = kDofCount;
inline constexpr std::uint8_t kMagic0 = 'P';
inline constexpr std::uint8_t kMagic1 = 'T';
inline constexpr std::uint8_t kVersion = 1;
inline constexpr std::size_t kHeaderSize = 8;  // magic (2), version, type, seq (4)
// The standard atmosphere: the default of the gauge/absolute conversion.
inline constexpr double kStandardAtmospherePa = 101325.0;

enum class MessageType : std::uint8_t { kSetpoint = 0x01, kConfig = 0x02, kState = 0x03 };
enum class Mode : std::uint8_t { kSafe = 0, kPressure = 1 };

// STATE.status bits.
inline constexpr std::uint16_t kStatusWatchdogTripped = 0x0001;  // SAFE since no SETPOINT came
inline constexpr std::uint16_t kStatusSupplyLow = 0x0002;        // supply below the highest p_max
inline constexpr std::uint16_t kStatusClamped = 0x0004;          // a setpoint was clamped
inline constexpr std::uint16_t kStatusSensorFault = 0x0008;      // a pressure sensor failed
inline constexpr std::uint16_t kStatusSlewLimited = 0x0010;      // a setpoint ramps at its limit
inline constexpr std::uint16_t kStatusConfigRejected = 0x0020;   // the last CONFIG was refused

using Pressures = std::array<float, kChannels>;  // absolute Pa

struct Setpoint {
  Mode mode = Mode::kSafe;
  Pressures pressure_pa{};  // absolute; ignored in SAFE
  bool operator==(const Setpoint&) const = default;
};

struct Config {
  std::uint16_t watchdog_ms = 100;  // SAFE after this long without a valid SETPOINT
  Pressures min_pa{};               // absolute
  Pressures max_pa{};               // absolute
  Pressures slew_pa_per_s{};        // > 0
  bool operator==(const Config&) const = default;
};

struct State {
  std::uint32_t seq_echo = 0;          // seq of the last SETPOINT taken (0: none yet)
  std::uint32_t config_seq = 0;        // seq of the CONFIG in force (0: the terminal's defaults)
  std::uint64_t terminal_time_us = 0;  // the terminal's monotonic clock
  std::uint16_t status = 0;
  Mode mode = Mode::kSafe;  // what the terminal does now
  float supply_pa = 0.0F;   // absolute
  float exhaust_pa = 0.0F;  // absolute
  Pressures measured_pa{};  // absolute
  Pressures active_pa{};    // the setpoints after clamps and slew limits, absolute
  bool operator==(const State&) const = default;
};

using Message = std::variant<Setpoint, Config, State>;

struct Datagram {
  std::uint32_t seq = 0;  // per sender, from 1, wraps
  Message message;
  bool operator==(const Datagram&) const = default;
};

inline constexpr std::size_t kSetpointSize = kHeaderSize + 4 + 4 * kChannels;
inline constexpr std::size_t kConfigSize = kHeaderSize + 4 + 3 * 4 * kChannels;
inline constexpr std::size_t kStateSize = kHeaderSize + 20 + 8 + 2 * 4 * kChannels;
inline constexpr std::size_t kMaxDatagramSize = kConfigSize;

// Why a datagram was refused: the first byte at fault and the field it is in.
enum class ErrorKind { kShort, kBadMagic, kBadVersion, kBadType, kBadLength, kBadValue };
struct DecodeError {
  ErrorKind kind = ErrorKind::kShort;
  std::size_t offset = 0;
  std::string message;  // "byte 2 (version): ..."
};

struct Decoded {
  bool ok = false;
  Datagram datagram;  // when ok
  DecodeError error;  // when not
};

// The datagram's bytes; Encode(d) decodes back to d.
std::string Encode(const Datagram& datagram);
// Checks everything: magic, version, type, the exact length of the type, and each value (a
// known mode, 12 channels, reserved bytes 0, finite non-negative pressures, min <= max, slew and
// watchdog > 0, the defined status bits only).
Decoded Decode(std::string_view bytes);

// The graph's gauge pascal and the wire's absolute pascal.
inline float ToAbsolute(double gauge_pa, double atmosphere_pa) {
  return static_cast<float>(gauge_pa + atmosphere_pa);
}
inline double ToGauge(float absolute_pa, double atmosphere_pa) {
  return static_cast<double>(absolute_pa) - atmosphere_pa;
}

}  // namespace plexus::hand::valve
