// GCC 12 at -O2 says the StreamFault that std::variant moves while the events vector grows "may
// be used uninitialized": a false positive of its variant move (the family of GCC bug 80635),
// reported at the struct's declaration in the header, hence before the include.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "neck/imu_link/imu_protocol.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "common/framing/cobs.h"
#include "common/framing/little_endian.h"

namespace plexus::neck::imu {

namespace {

constexpr std::size_t kHelloPayload = 2;
constexpr std::size_t kInfoPayload = 13;
constexpr std::size_t kSamplePayload = 20;
// Bytes of a frame or line in progress kept for decoding and for quoting in messages (a board's
// error line is longer than a legacy line, and worth quoting whole).
constexpr std::size_t kKeptBytes = 96;

using framing::GetU16;
using framing::GetU32;
using framing::GetU8;
using framing::PutU16;
using framing::PutU32;
using framing::PutU8;

const char* TypeName(MessageType type) {
  switch (type) {
    case MessageType::kHello:
      return "HELLO";
    case MessageType::kInfo:
      return "INFO";
    case MessageType::kSample:
      return "SAMPLE";
    case MessageType::kLegacy:
      return "LEGACY";
  }
  return "?";
}

// A line quoted with its unprintable bytes escaped ("\x01", "\r").
std::string Quote(std::string_view bytes) {
  std::string text = "\"";
  for (const char c : bytes) {
    if (c == '\r') {
      text += "\\r";
    } else if (c == '\n') {
      text += "\\n";
    } else if (c == '"' || c == '\\') {
      text += '\\';
      text += c;
    } else if (c >= 0x20 && c < 0x7F) {
      text += c;
    } else {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", static_cast<unsigned char>(c));
      text += escaped;
    }
  }
  return text + "\"";
}

std::string Payload(const Message& message) {
  std::string out;
  if (const auto* hello = std::get_if<Hello>(&message)) {
    PutU16(out, hello->rate_hz);
  } else if (const auto* info = std::get_if<Info>(&message)) {
    PutU16(out, info->firmware);
    PutU8(out, info->mpu_who_am_i);
    PutU8(out, info->mag_who_am_i);
    for (const std::uint8_t asa : info->mag_asa) PutU8(out, asa);
    PutU16(out, info->output_rate_hz);
    PutU8(out, info->mag_rate_hz);
    PutU16(out, info->stream_rate_hz);
    PutU8(out, info->reset_cause);
  } else if (const auto* sample = std::get_if<Sample>(&message)) {
    for (const auto* axes : {&sample->accel, &sample->gyro, &sample->mag}) {
      for (const std::int16_t value : *axes) PutU16(out, static_cast<std::uint16_t>(value));
    }
    PutU8(out, sample->scales);
    PutU8(out, sample->status);
  }
  return out;
}

MessageType TypeOf(const Message& message) {
  return static_cast<MessageType>(message.index() + 1);  // the variant's order is the types'
}

}  // namespace

std::uint16_t Crc16(std::string_view bytes) {
  std::uint16_t crc = 0xFFFF;
  for (const char c : bytes) {
    crc ^= static_cast<std::uint16_t>(static_cast<std::uint8_t>(c) << 8);
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000) != 0 ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021)
                                : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

std::string Encode(const Frame& frame, std::uint16_t crc_error) {
  std::string raw;
  PutU8(raw, kVersionByte);
  PutU8(raw, static_cast<std::uint8_t>(TypeOf(frame.message)));
  PutU8(raw, frame.flags);
  PutU16(raw, frame.seq);
  PutU32(raw, frame.device_us);
  raw += Payload(frame.message);
  PutU16(raw, Crc16(raw) ^ crc_error);
  std::string wire = framing::CobsEncode(raw);
  wire.push_back('\0');
  return wire;
}

std::string EncodeSwitchToBinary(std::uint16_t rate_hz, std::uint16_t seq) {
  return std::string(1, '\0') + Encode(Frame{.seq = seq, .message = Hello{.rate_hz = rate_hz}});
}

std::string EncodeLegacyReply(const LegacyReading& reading) {
  char line[64];
  std::snprintf(line, sizeof line, "i%.2f,o%.2f\n", reading.inclination, reading.orientation);
  return line;
}

// ---- StreamReceiver. ----

void StreamReceiver::Feed(std::string_view bytes, std::vector<StreamEvent>& events) {
  for (const char c : bytes) {
    const auto byte = static_cast<std::uint8_t>(c);
    switch (state_) {
      case State::kIdle:
        if (byte == 0 || c == '\r' || c == '\n') break;
        if (byte <= kMaxEncodedSize) {
          state_ = State::kFrame;
        } else if (receiver_ == Receiver::kBoard) {
          if (c == 'i') events.push_back(ReceivedRequest{.offset = offset_});
          break;
        } else {
          state_ = State::kLine;
        }
        start_ = offset_;
        pending_.clear();
        pending_bytes_ = 0;
        [[fallthrough]];
      case State::kFrame:
      case State::kLine:
        if (state_ == State::kFrame && byte == 0) {
          ++pending_bytes_;
          EndFrame(events);
          break;
        }
        if (state_ == State::kLine && byte == 0) {
          Cut("a 0x00 ended it", events);
          break;
        }
        if (pending_.size() < kKeptBytes) pending_ += c;
        ++pending_bytes_;
        if (state_ == State::kLine && c == '\n') EndLine(events);
        break;
    }
    ++offset_;
  }
}

void StreamReceiver::Gap(std::vector<StreamEvent>& events) { Cut("the link went quiet", events); }

void StreamReceiver::Restart(std::vector<StreamEvent>& events) {
  Cut("the link was lost", events);
  offset_ = 0;
}

void StreamReceiver::Cut(const char* why, std::vector<StreamEvent>& events) {
  if (state_ == State::kFrame) {
    Fault(FaultKind::kTruncated,
          "frame " + framing::HexPrefix(pending_) + " cut short (" + why + ")", events);
  } else if (state_ == State::kLine) {
    Fault(FaultKind::kTruncated, "line " + Quote(pending_) + " cut short (" + why + ")", events);
  }
}

void StreamReceiver::Fault(FaultKind kind, std::string message, std::vector<StreamEvent>& events) {
  events.push_back(StreamFault{.kind = kind,
                               .offset = start_,
                               .bytes = pending_bytes_,
                               .message = "byte " + std::to_string(start_) + ": " + message});
  state_ = State::kIdle;
}

void StreamReceiver::EndLine(std::vector<StreamEvent>& events) {
  std::string_view line = pending_;
  if (pending_bytes_ > kMaxLineLength + 1) {
    Fault(FaultKind::kGarbage,
          std::to_string(pending_bytes_) + " bytes outside any frame or line: " + Quote(line) +
              (pending_bytes_ > pending_.size() ? "..." : ""),
          events);
    return;
  }
  line.remove_suffix(1);  // '\n'
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line == kBanner) {
    events.push_back(ReceivedBanner{.offset = start_});
    state_ = State::kIdle;
    return;
  }
  // i<inclination>,o<orientation>, each letter optional (the paper's host strips them).
  std::string_view rest = line;
  const bool looks_like_reply =
      !rest.empty() && (rest[0] == 'i' || rest[0] == '-' || (rest[0] >= '0' && rest[0] <= '9'));
  if (!looks_like_reply) {
    Fault(FaultKind::kGarbage,
          std::to_string(pending_bytes_) + " bytes outside any frame or line: " + Quote(pending_),
          events);
    return;
  }
  const auto number = [&rest](double& value) {
    const auto [end, error] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
    if (error != std::errc() || end == rest.data()) return false;
    rest.remove_prefix(static_cast<std::size_t>(end - rest.data()));
    return true;
  };
  LegacyReading reading;
  if (rest.starts_with('i')) rest.remove_prefix(1);
  bool parsed = number(reading.inclination) && rest.starts_with(',');
  if (parsed) {
    rest.remove_prefix(1);
    if (rest.starts_with('o')) rest.remove_prefix(1);
    parsed = number(reading.orientation) && rest.empty();
  }
  if (!parsed) {
    Fault(FaultKind::kMalformed, Quote(pending_) + " is not a reply i<inclination>,o<orientation>",
          events);
    return;
  }
  if (!std::isfinite(reading.inclination) || !std::isfinite(reading.orientation)) {
    Fault(FaultKind::kMalformed, Quote(pending_) + " holds a number that is not finite", events);
    return;
  }
  events.push_back(ReceivedReading{.offset = start_, .reading = reading});
  state_ = State::kIdle;
}

void StreamReceiver::EndFrame(std::vector<StreamEvent>& events) {
  const std::uint64_t encoded_size = pending_bytes_ - 1;
  if (encoded_size > kMaxEncodedSize) {
    Fault(FaultKind::kMalformed,
          "a frame of " + std::to_string(encoded_size) + " bytes; at most " +
              std::to_string(kMaxEncodedSize) + " are sent: " + framing::HexPrefix(pending_),
          events);
    return;
  }
  const std::optional<std::string> decoded = framing::CobsDecode(pending_);
  if (!decoded) {
    Fault(FaultKind::kMalformed, "frame " + framing::HexPrefix(pending_) + " is not COBS", events);
    return;
  }
  const std::string_view raw = *decoded;
  if (raw.size() < kHeaderSize + kCrcSize) {
    Fault(FaultKind::kMalformed,
          "frame " + framing::HexPrefix(raw) + " of " + std::to_string(raw.size()) +
              " bytes; a header and CRC take " + std::to_string(kHeaderSize + kCrcSize),
          events);
    return;
  }
  const std::uint16_t sent = GetU16(raw, raw.size() - kCrcSize);
  const std::uint16_t computed = Crc16(raw.substr(0, raw.size() - kCrcSize));
  if (sent != computed) {
    char numbers[40];
    std::snprintf(numbers, sizeof numbers, ": computed %04X, sent %04X", computed, sent);
    Fault(FaultKind::kBadChecksum, "bad checksum in frame " + framing::HexPrefix(raw) + numbers,
          events);
    return;
  }
  const std::uint8_t version = GetU8(raw, 0);
  if ((version >> 4) != kProtocolMajor) {
    Fault(FaultKind::kMalformed,
          "frame of protocol " + std::to_string(version >> 4) + "." + std::to_string(version & 15) +
              "; this end speaks " + std::to_string(kProtocolMajor) + ".x",
          events);
    return;
  }
  const std::uint8_t type = GetU8(raw, 1);
  const std::string_view payload = raw.substr(kHeaderSize, raw.size() - kHeaderSize - kCrcSize);
  Frame frame{.flags = GetU8(raw, 2), .seq = GetU16(raw, 3), .device_us = GetU32(raw, 5)};
  // Longer payloads than this end knows are a newer minor version's: their tail is ignored.
  const auto needs = [&](std::size_t size, MessageType kind) {
    if (payload.size() >= size) return true;
    Fault(FaultKind::kMalformed,
          std::string(TypeName(kind)) + " frame with a payload of " +
              std::to_string(payload.size()) + " bytes; it takes " + std::to_string(size),
          events);
    return false;
  };
  const bool for_board = type == static_cast<std::uint8_t>(MessageType::kHello) ||
                         type == static_cast<std::uint8_t>(MessageType::kLegacy);
  const bool for_host = type == static_cast<std::uint8_t>(MessageType::kInfo) ||
                        type == static_cast<std::uint8_t>(MessageType::kSample);
  if (!for_board && !for_host) {
    char text[48];
    std::snprintf(text, sizeof text, "frame of unknown type 0x%02X", type);
    Fault(FaultKind::kMalformed, text, events);
    return;
  }
  if (for_board != (receiver_ == Receiver::kBoard)) {
    Fault(FaultKind::kMalformed,
          std::string("a ") + TypeName(static_cast<MessageType>(type)) + " frame, which " +
              (for_board ? "the host" : "the board") + " sends, not this end",
          events);
    return;
  }
  switch (static_cast<MessageType>(type)) {
    case MessageType::kHello:
      if (!needs(kHelloPayload, MessageType::kHello)) return;
      frame.message = Hello{.rate_hz = GetU16(payload, 0)};
      break;
    case MessageType::kInfo: {
      if (!needs(kInfoPayload, MessageType::kInfo)) return;
      frame.message = Info{.firmware = GetU16(payload, 0),
                           .mpu_who_am_i = GetU8(payload, 2),
                           .mag_who_am_i = GetU8(payload, 3),
                           .mag_asa = {GetU8(payload, 4), GetU8(payload, 5), GetU8(payload, 6)},
                           .output_rate_hz = GetU16(payload, 7),
                           .mag_rate_hz = GetU8(payload, 9),
                           .stream_rate_hz = GetU16(payload, 10),
                           .reset_cause = GetU8(payload, 12)};
      break;
    }
    case MessageType::kSample: {
      if (!needs(kSamplePayload, MessageType::kSample)) return;
      Sample sample;
      for (std::size_t axis = 0; axis < 3; ++axis) {
        sample.accel[axis] = static_cast<std::int16_t>(GetU16(payload, 2 * axis));
        sample.gyro[axis] = static_cast<std::int16_t>(GetU16(payload, 6 + 2 * axis));
        sample.mag[axis] = static_cast<std::int16_t>(GetU16(payload, 12 + 2 * axis));
      }
      sample.scales = GetU8(payload, 18);
      sample.status = GetU8(payload, 19);
      frame.message = sample;
      break;
    }
    case MessageType::kLegacy:
      frame.message = Legacy{};
      break;
  }
  events.push_back(ReceivedFrame{.offset = start_, .frame = frame});
  state_ = State::kIdle;
}

// ---- Units and time. ----

SiSample ToSi(const Sample& sample, const std::array<std::uint8_t, 3>& mag_asa, MagAxes axes) {
  SiSample si;
  const double accel_lsb = (2 << (sample.scales & 3)) / 32768.0 * kStandardGravity;
  const double gyro_lsb = (250 << ((sample.scales >> 2) & 3)) / 32768.0 * (M_PI / 180.0);
  const double mag_lsb = (sample.scales & kScaleMag16Bit) != 0 ? 0.15 : 0.6;
  std::array<double, 3> mag{};
  for (std::size_t axis = 0; axis < 3; ++axis) {
    si.specific_force[axis] = sample.accel[axis] * accel_lsb;
    si.angular_velocity[axis] = sample.gyro[axis] * gyro_lsb;
    // AK8963 datasheet 8.3.11: Hadj = H ((ASA - 128) 0.5 / 128 + 1).
    mag[axis] = sample.mag[axis] * mag_lsb * ((mag_asa[axis] - 128) * 0.5 / 128.0 + 1.0);
  }
  const double z_sign = axes == MagAxes::kBodyFrame ? -1.0 : 1.0;
  si.magnetic_field = {mag[1], mag[0], z_sign * mag[2]};
  si.magnetic_field_new = (sample.status & kStatusMagNew) != 0;
  return si;
}

std::int64_t DeviceClock::ToHost(std::uint32_t device_us, std::int64_t arrival_ns) {
  if (!started_) {
    started_ = true;
    unwrapped_us_ = device_us;
    offset_ns_ = arrival_ns - unwrapped_us_ * 1000;
  } else {
    // Wrap-aware: the counter moved by this much, forwards or (a few frames late) backwards.
    unwrapped_us_ += static_cast<std::int32_t>(device_us - last_us_);
    const auto allowed =
        static_cast<std::int64_t>(kDriftAllowance * 1000.0 * (unwrapped_us_ - offset_at_us_));
    offset_ns_ = std::min(offset_ns_ + std::max<std::int64_t>(allowed, 0),
                          arrival_ns - unwrapped_us_ * 1000);
  }
  last_us_ = device_us;
  offset_at_us_ = unwrapped_us_;
  return unwrapped_us_ * 1000 + offset_ns_;
}

}  // namespace plexus::neck::imu
