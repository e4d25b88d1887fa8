#include "hand/valve_terminal/valve_protocol.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "common/framing/little_endian.h"

namespace plexus::hand::valve {

namespace {

constexpr std::uint16_t kStatusDefined = kStatusWatchdogTripped | kStatusSupplyLow |
                                         kStatusClamped | kStatusSensorFault | kStatusSlewLimited |
                                         kStatusConfigRejected;

using framing::PutF32;
using framing::PutU16;
using framing::PutU32;
using framing::PutU64;
using framing::PutU8;
void PutAll(std::string& out, const Pressures& values) {
  for (const float value : values) PutF32(out, value);
}

// Reads fields in order and records the first refusal with its offset and field name.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}

  // The datagram's size was checked against its type's before any field is read.
  std::uint8_t U8() { return Next<std::uint8_t>(); }
  std::uint16_t U16() { return Next<std::uint16_t>(); }
  std::uint32_t U32() { return Next<std::uint32_t>(); }
  std::uint64_t U64() { return Next<std::uint64_t>(); }
  float F32() { return std::bit_cast<float>(U32()); }
  std::size_t at() const { return at_; }

  // A pressure field of 12: finite and not negative (absolute pascal).
  bool Pressures(const char* field, valve::Pressures& values, DecodeError& error) {
    for (std::size_t i = 0; i < kChannels; ++i) {
      const std::size_t offset = at_;
      values[i] = F32();
      if (!std::isfinite(values[i]) || values[i] < 0.0F) {
        error = Refuse(ErrorKind::kBadValue, offset, field, i, values[i]);
        return false;
      }
    }
    return true;
  }
  // `channel` of a field of 12, or kNoChannel.
  static constexpr std::size_t kNoChannel = kChannels;
  static DecodeError Refuse(ErrorKind kind, std::size_t offset, const char* field,
                            std::size_t channel, float value) {
    char name[32];
    if (channel == kNoChannel) {
      std::snprintf(name, sizeof name, "%s", field);
    } else {
      std::snprintf(name, sizeof name, "%s[%zu]", field, channel);
    }
    char text[160];
    std::snprintf(text, sizeof text,
                  "byte %zu (%s): %g is not an absolute pressure (finite, >= 0 Pa)", offset, name,
                  static_cast<double>(value));
    return {kind, offset, text};
  }

 private:
  template <typename T>
  T Next() {
    const T value = framing::GetLittleEndian<T>(bytes_, at_);
    at_ += sizeof(T);
    return value;
  }

  std::string_view bytes_;
  std::size_t at_ = 0;
};

DecodeError Error(ErrorKind kind, std::size_t offset, const char* field, const char* format,
                  unsigned long long value) {
  char what[128];
  std::snprintf(what, sizeof what, format, value);
  char text[192];
  std::snprintf(text, sizeof text, "byte %zu (%s): %s", offset, field, what);
  return {kind, offset, text};
}

std::size_t SizeOf(MessageType type) {
  switch (type) {
    case MessageType::kSetpoint:
      return kSetpointSize;
    case MessageType::kConfig:
      return kConfigSize;
    case MessageType::kState:
      return kStateSize;
  }
  return 0;
}

const char* NameOf(MessageType type) {
  switch (type) {
    case MessageType::kSetpoint:
      return "SETPOINT";
    case MessageType::kConfig:
      return "CONFIG";
    case MessageType::kState:
      return "STATE";
  }
  return "?";
}

// The channel count byte: 12 in this version.
bool Channels(Reader& in, DecodeError& error) {
  const std::size_t offset = in.at();
  const std::uint8_t n = in.U8();
  if (n == kChannels) return true;
  error = Error(ErrorKind::kBadValue, offset, "n", "%llu channels, this version has 12", n);
  return false;
}
bool Zero(Reader& in, const char* field, DecodeError& error) {
  const std::size_t offset = in.at();
  const std::uint8_t value = in.U8();
  if (value == 0) return true;
  error = Error(ErrorKind::kBadValue, offset, field, "0x%02llX, reserved: must be 0", value);
  return false;
}
bool ModeByte(Reader& in, Mode& mode, DecodeError& error) {
  const std::size_t offset = in.at();
  const std::uint8_t value = in.U8();
  if (value > static_cast<std::uint8_t>(Mode::kPressure)) {
    error =
        Error(ErrorKind::kBadValue, offset, "mode", "%llu, valid: 0 (SAFE), 1 (PRESSURE)", value);
    return false;
  }
  mode = static_cast<Mode>(value);
  return true;
}

bool DecodeSetpoint(Reader& in, Setpoint& setpoint, DecodeError& error) {
  return ModeByte(in, setpoint.mode, error) && Channels(in, error) && Zero(in, "flags", error) &&
         Zero(in, "reserved", error) && in.Pressures("setpoint", setpoint.pressure_pa, error);
}

bool DecodeConfig(Reader& in, Config& config, DecodeError& error) {
  if (!Channels(in, error) || !Zero(in, "flags", error)) return false;
  const std::size_t watchdog_at = in.at();
  config.watchdog_ms = in.U16();
  if (config.watchdog_ms == 0) {
    error = Error(ErrorKind::kBadValue, watchdog_at, "watchdog_ms", "%llu ms, must be >= 1", 0);
    return false;
  }
  const std::size_t max_at = in.at() + 4 * kChannels;
  if (!in.Pressures("p_min", config.min_pa, error) ||
      !in.Pressures("p_max", config.max_pa, error)) {
    return false;
  }
  for (std::size_t i = 0; i < kChannels; ++i) {
    if (config.min_pa[i] > config.max_pa[i]) {
      error = Error(ErrorKind::kBadValue, max_at + 4 * i, "p_max",
                    "channel %llu: p_max below p_min", i);
      return false;
    }
  }
  const std::size_t slew_at = in.at();
  if (!in.Pressures("slew", config.slew_pa_per_s, error)) return false;
  for (std::size_t i = 0; i < kChannels; ++i) {
    if (config.slew_pa_per_s[i] <= 0.0F) {
      error = Error(ErrorKind::kBadValue, slew_at + 4 * i, "slew",
                    "channel %llu: the slew limit must be > 0 Pa/s", i);
      return false;
    }
  }
  return true;
}

bool DecodeState(Reader& in, State& state, DecodeError& error) {
  state.seq_echo = in.U32();
  state.config_seq = in.U32();
  state.terminal_time_us = in.U64();
  const std::size_t status_at = in.at();
  state.status = in.U16();
  if ((state.status & ~kStatusDefined) != 0) {
    error = Error(ErrorKind::kBadValue, status_at, "status",
                  "bits 0x%04llX are not defined in version 1 (0x003F are)",
                  state.status & ~kStatusDefined);
    return false;
  }
  if (!ModeByte(in, state.mode, error) || !Channels(in, error)) return false;
  const std::size_t supply_at = in.at();
  state.supply_pa = in.F32();
  state.exhaust_pa = in.F32();
  for (const auto& [value, field, offset] :
       {std::tuple{state.supply_pa, "p_supply", supply_at},
        std::tuple{state.exhaust_pa, "p_exhaust", supply_at + 4}}) {
    if (!std::isfinite(value) || value < 0.0F) {
      error = Reader::Refuse(ErrorKind::kBadValue, offset, field, Reader::kNoChannel, value);
      return false;
    }
  }
  return in.Pressures("p_measured", state.measured_pa, error) &&
         in.Pressures("p_active", state.active_pa, error);
}

}  // namespace

std::string Encode(const Datagram& datagram) {
  std::string out;
  out.reserve(kMaxDatagramSize);
  PutU8(out, kMagic0);
  PutU8(out, kMagic1);
  PutU8(out, kVersion);
  if (const auto* setpoint = std::get_if<Setpoint>(&datagram.message)) {
    PutU8(out, static_cast<std::uint8_t>(MessageType::kSetpoint));
    PutU32(out, datagram.seq);
    PutU8(out, static_cast<std::uint8_t>(setpoint->mode));
    PutU8(out, kChannels);
    PutU8(out, 0);  // flags
    PutU8(out, 0);  // reserved
    PutAll(out, setpoint->pressure_pa);
  } else if (const auto* config = std::get_if<Config>(&datagram.message)) {
    PutU8(out, static_cast<std::uint8_t>(MessageType::kConfig));
    PutU32(out, datagram.seq);
    PutU8(out, kChannels);
    PutU8(out, 0);  // flags
    PutU16(out, config->watchdog_ms);
    PutAll(out, config->min_pa);
    PutAll(out, config->max_pa);
    PutAll(out, config->slew_pa_per_s);
  } else {
    const auto& state = std::get<State>(datagram.message);
    PutU8(out, static_cast<std::uint8_t>(MessageType::kState));
    PutU32(out, datagram.seq);
    PutU32(out, state.seq_echo);
    PutU32(out, state.config_seq);
    PutU64(out, state.terminal_time_us);
    PutU16(out, state.status);
    PutU8(out, static_cast<std::uint8_t>(state.mode));
    PutU8(out, kChannels);
    PutF32(out, state.supply_pa);
    PutF32(out, state.exhaust_pa);
    PutAll(out, state.measured_pa);
    PutAll(out, state.active_pa);
  }
  return out;
}

Decoded Decode(std::string_view bytes) {
  Decoded result;
  DecodeError& error = result.error;
  if (bytes.size() < kHeaderSize) {
    error = Error(ErrorKind::kShort, bytes.size(), "header",
                  "the datagram ends after %llu bytes, a header has 8", bytes.size());
    return result;
  }
  Reader in(bytes);
  if (in.U8() != kMagic0 || in.U8() != kMagic1) {
    error = Error(ErrorKind::kBadMagic, 0, "magic", "0x%04llX, not 'P' 'T' (0x5054)",
                  static_cast<unsigned long long>(static_cast<std::uint8_t>(bytes[0])) << 8 |
                      static_cast<std::uint8_t>(bytes[1]));
    return result;
  }
  const std::uint8_t version = in.U8();
  if (version != kVersion) {
    error = Error(ErrorKind::kBadVersion, 2, "version",
                  "version %llu, this end speaks PTP version 1", version);
    return result;
  }
  const std::uint8_t type_byte = in.U8();
  const auto type = static_cast<MessageType>(type_byte);
  if (type_byte < 0x01 || type_byte > 0x03) {
    error = Error(ErrorKind::kBadType, 3, "type",
                  "0x%02llX, valid: 0x01 SETPOINT, 0x02 CONFIG, 0x03 STATE", type_byte);
    return result;
  }
  result.datagram.seq = in.U32();
  if (bytes.size() != SizeOf(type)) {
    char text[160];
    std::snprintf(text, sizeof text, "byte %zu (length): %s is %zu bytes, this datagram %zu",
                  std::min(bytes.size(), SizeOf(type)), NameOf(type), SizeOf(type), bytes.size());
    error = {ErrorKind::kBadLength, std::min(bytes.size(), SizeOf(type)), text};
    return result;
  }
  bool ok = false;
  switch (type) {
    case MessageType::kSetpoint:
      ok = DecodeSetpoint(in, result.datagram.message.emplace<Setpoint>(), error);
      break;
    case MessageType::kConfig:
      ok = DecodeConfig(in, result.datagram.message.emplace<Config>(), error);
      break;
    case MessageType::kState:
      ok = DecodeState(in, result.datagram.message.emplace<State>(), error);
      break;
  }
  result.ok = ok;
  return result;
}

}  // namespace plexus::hand::valve
