// GCC 12 at -O2 says the StreamFault that std::variant moves while the events vector grows "may
// be used uninitialized": a false positive of its variant move (the family of GCC bug 80635).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "hand/sensor_hub/hub_protocol.h"

#include <cmath>
#include <cstdio>
#include <optional>

#include "common/framing/cobs.h"
#include "common/framing/crc32c.h"
#include "common/framing/little_endian.h"
#include "hand/bno055/bno055_registers.h"

namespace plexus::hand::hub {

namespace {

// The longest frame a receiver takes, COBS-encoded.
constexpr std::size_t kMaxEncodedSize = framing::CobsMaxEncodedSize(kMaxFrameSize);

using framing::PutU16;
using framing::PutU32;
using framing::PutU64;
using framing::PutU8;

template <std::size_t N>
void PutI16s(std::string& out, const std::array<std::int16_t, N>& values) {
  for (const std::int16_t value : values) PutU16(out, static_cast<std::uint16_t>(value));
}
template <std::size_t N>
void PutBytes(std::string& out, const std::array<std::uint8_t, N>& bytes) {
  for (const std::uint8_t byte : bytes) PutU8(out, byte);
}

std::string Payload(const Message& message) {
  std::string out;
  std::visit(
      [&out](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, ImuFrame>) {
          PutU32(out, m.sample_counter);
          PutU8(out, m.count);
          for (std::size_t i = 0; i < m.count && i < kSensorCount; ++i) {
            const SensorEntry& e = m.entries[i];
            PutU8(out, e.sensor_id);
            PutU8(out, e.status);
            PutU8(out, e.calib_stat);
            PutU8(out, e.sys_status);
            PutI16s(out, e.acc);
            PutI16s(out, e.gyr);
            PutI16s(out, e.mag);
            PutI16s(out, e.quat);
            PutU16(out, static_cast<std::uint16_t>(e.dt_us));
          }
        } else if constexpr (std::is_same_v<T, HubStatus>) {
          PutU16(out, m.firmware);
          PutU16(out, m.cycle_us);
          PutU8(out, m.reset_cause);
          PutU8(out, m.bus_count);
          for (std::size_t i = 0; i < m.bus_count && i < kMaxBuses; ++i) {
            PutU16(out, m.buses[i].errors);
            PutU16(out, m.buses[i].nacks);
          }
          PutU8(out, m.sensor_count);
          for (std::size_t i = 0; i < m.sensor_count && i < kSensorCount; ++i) {
            const SensorInfo& s = m.sensors[i];
            PutU8(out, s.sensor_id);
            PutU8(out, s.chip_id);
            PutU16(out, s.sw_rev);
            PutU8(out, s.sys_err);
            PutU8(out, s.st_result);
            PutU8(out, s.bus);
            PutBytes(out, s.uid);
          }
        } else if constexpr (std::is_same_v<T, SetMode>) {
          PutU16(out, m.sensor_mask);
          PutU8(out, m.opr_mode);
          PutU16(out, m.rate_hz);
        } else if constexpr (std::is_same_v<T, GetCalib>) {
          PutU8(out, m.sensor_id);
        } else if constexpr (std::is_same_v<T, CalibBlob> || std::is_same_v<T, SetCalib>) {
          PutU8(out, m.sensor_id);
          PutBytes(out, m.uid);
          PutBytes(out, m.data);
        } else if constexpr (std::is_same_v<T, Reset>) {
          PutU16(out, m.sensor_mask);
        } else if constexpr (std::is_same_v<T, Sync>) {
          PutU64(out, m.host_time_ns);
        } else if constexpr (std::is_same_v<T, Ack>) {
          PutU8(out, static_cast<std::uint8_t>(m.command));
          PutU16(out, m.command_seq);
          PutU8(out, static_cast<std::uint8_t>(m.status));
          PutU64(out, m.echo);
        }
      },
      message);
  return out;
}

bool SentByHub(std::uint8_t type) {
  return type == 0x01 || type == 0x02 || type == 0x12 || type == 0x7F;
}
bool SentByHost(std::uint8_t type) {
  return type == 0x10 || type == 0x11 || type == 0x13 || type == 0x16 || type == 0x17;
}

// A payload field's name, put into words only for an error: "entries[3].acc[1]".
struct Field {
  const char* name;
  int index = -1;  // of `name`'s element, for an array of records
  const char* member = nullptr;
  int element = -1;  // of the field itself, for an array of numbers

  std::string Text() const {
    std::string text = name;
    if (index >= 0) text += "[" + std::to_string(index) + "]";
    if (member != nullptr) text += std::string(".") + member;
    if (element >= 0) text += "[" + std::to_string(element) + "]";
    return text;
  }
  Field At(int i) const {
    Field field = *this;
    field.element = i;
    return field;
  }
};
Field Indexed(const char* array, std::size_t index, const char* member) {
  return {array, static_cast<int>(index), member};
}

// Reads a payload field by field; the first failure names its byte offset in the frame and its
// field, and every later read fails too.
class Reader {
 public:
  Reader(std::string_view frame, std::size_t begin, std::size_t end, const char* type)
      : frame_(frame), at_(begin), end_(end), type_(type) {}

  bool ok() const { return !failed_; }
  const DecodeError& error() const { return error_; }
  std::size_t at() const { return at_; }

  std::uint8_t U8(const Field& field) { return Take(1, field) ? Byte(at_ - 1) : 0; }
  std::uint16_t U16(const Field& field) {
    return Take(2, field) ? framing::GetU16(frame_, at_ - 2) : 0;
  }
  std::uint64_t U64(const Field& field) {
    return Take(8, field) ? framing::GetU64(frame_, at_ - 8) : 0;
  }
  std::uint32_t U32(const Field& field) {
    return Take(4, field) ? framing::GetU32(frame_, at_ - 4) : 0;
  }
  template <std::size_t N>
  void I16s(const Field& field, std::array<std::int16_t, N>& out) {
    for (std::size_t i = 0; i < N; ++i) {
      out[i] = static_cast<std::int16_t>(U16(field.At(static_cast<int>(i))));
    }
  }
  template <std::size_t N>
  void Bytes(const Field& field, std::array<std::uint8_t, N>& out) {
    if (!Take(N, field)) return;
    for (std::size_t i = 0; i < N; ++i) out[i] = Byte(at_ - N + i);
  }
  // A field read `size` bytes back whose value is wrong.
  void Fail(std::size_t offset, const Field& field, const std::string& why) {
    if (failed_) return;
    failed_ = true;
    error_ = {.kind = FaultKind::kMalformed,
              .offset = offset,
              .field = field.Text(),
              .message = "frame byte " + std::to_string(offset) + " (" + type_ + " " +
                         field.Text() + "): " + why};
  }

 private:
  std::uint8_t Byte(std::size_t at) const { return framing::GetU8(frame_, at); }
  bool Take(std::size_t size, const Field& field) {
    if (failed_) return false;
    if (at_ + size > end_) {
      Fail(at_, field,
           "the payload ends at frame byte " + std::to_string(end_) + ", inside this field");
      return false;
    }
    at_ += size;
    return true;
  }

  std::string_view frame_;
  std::size_t at_;
  std::size_t end_;
  const char* type_;
  bool failed_ = false;
  DecodeError error_;
};

std::string SensorIdError(unsigned id) {
  return "sensor id " + std::to_string(id) + "; ids are 0 (" + std::string(kSensorNames[0]) +
         ") ... " + std::to_string(kSensorCount - 1) + " (" +
         std::string(kSensorNames[kSensorCount - 1]) + ")";
}

std::uint8_t ReadSensorId(Reader& reader, const Field& field) {
  const std::size_t at = reader.at();
  const std::uint8_t id = reader.U8(field);
  if (reader.ok() && id >= kSensorCount) reader.Fail(at, field, SensorIdError(id));
  return id;
}

std::uint16_t ReadMask(Reader& reader, const Field& field) {
  const std::size_t at = reader.at();
  const std::uint16_t mask = reader.U16(field);
  if (!reader.ok()) return mask;
  char text[96];
  if ((mask & ~kAllSensors) != 0) {
    std::snprintf(text, sizeof text, "mask 0x%04X names sensors above %zu; valid bits: 0x%04X",
                  mask, kSensorCount - 1, kAllSensors);
    reader.Fail(at, field, text);
  } else if (mask == 0) {
    reader.Fail(at, field, "mask 0x0000 names no sensor");
  }
  return mask;
}

// Each sensor at most once in a list.
void CheckUnique(Reader& reader, std::uint16_t& seen, std::uint8_t id, std::size_t at,
                 const Field& field) {
  if (!reader.ok()) return;
  if ((seen >> id) & 1u) reader.Fail(at, field, "sensor " + std::to_string(id) + " twice");
  seen = static_cast<std::uint16_t>(seen | (1u << id));
}

Message DecodePayload(MessageType type, Reader& r) {
  switch (type) {
    case MessageType::kImuFrame: {
      ImuFrame m;
      m.sample_counter = r.U32(Field{"sample_counter"});
      const std::size_t count_at = r.at();
      m.count = r.U8(Field{"count"});
      if (r.ok() && m.count > kSensorCount) {
        r.Fail(count_at, Field{"count"},
               std::to_string(m.count) + " entries; at most " + std::to_string(kSensorCount));
      }
      std::uint16_t seen = 0;
      for (std::size_t i = 0; r.ok() && i < m.count; ++i) {
        SensorEntry& e = m.entries[i];
        const std::size_t at = r.at();
        e.sensor_id = ReadSensorId(r, Indexed("entries", i, "sensor_id"));
        CheckUnique(r, seen, e.sensor_id, at, Indexed("entries", i, "sensor_id"));
        e.status = r.U8(Indexed("entries", i, "status"));
        e.calib_stat = r.U8(Indexed("entries", i, "calib_stat"));
        e.sys_status = r.U8(Indexed("entries", i, "sys_status"));
        r.I16s(Indexed("entries", i, "acc"), e.acc);
        r.I16s(Indexed("entries", i, "gyr"), e.gyr);
        r.I16s(Indexed("entries", i, "mag"), e.mag);
        r.I16s(Indexed("entries", i, "quat"), e.quat);
        e.dt_us = static_cast<std::int16_t>(r.U16(Indexed("entries", i, "dt_us")));
      }
      return m;
    }
    case MessageType::kHubStatus: {
      HubStatus m;
      m.firmware = r.U16(Field{"firmware"});
      m.cycle_us = r.U16(Field{"cycle_us"});
      m.reset_cause = r.U8(Field{"reset_cause"});
      const std::size_t buses_at = r.at();
      m.bus_count = r.U8(Field{"bus_count"});
      if (r.ok() && m.bus_count > kMaxBuses) {
        r.Fail(buses_at, Field{"bus_count"},
               std::to_string(m.bus_count) + " buses; at most " + std::to_string(kMaxBuses));
      }
      for (std::size_t i = 0; r.ok() && i < m.bus_count; ++i) {
        m.buses[i].errors = r.U16(Indexed("buses", i, "errors"));
        m.buses[i].nacks = r.U16(Indexed("buses", i, "nacks"));
      }
      const std::size_t count_at = r.at();
      m.sensor_count = r.U8(Field{"sensor_count"});
      if (r.ok() && m.sensor_count > kSensorCount) {
        r.Fail(
            count_at, Field{"sensor_count"},
            std::to_string(m.sensor_count) + " sensors; at most " + std::to_string(kSensorCount));
      }
      std::uint16_t seen = 0;
      for (std::size_t i = 0; r.ok() && i < m.sensor_count; ++i) {
        SensorInfo& s = m.sensors[i];
        const std::size_t at = r.at();
        s.sensor_id = ReadSensorId(r, Indexed("sensors", i, "sensor_id"));
        CheckUnique(r, seen, s.sensor_id, at, Indexed("sensors", i, "sensor_id"));
        s.chip_id = r.U8(Indexed("sensors", i, "chip_id"));
        s.sw_rev = r.U16(Indexed("sensors", i, "sw_rev"));
        s.sys_err = r.U8(Indexed("sensors", i, "sys_err"));
        s.st_result = r.U8(Indexed("sensors", i, "st_result"));
        const std::size_t bus_at = r.at();
        s.bus = r.U8(Indexed("sensors", i, "bus"));
        if (r.ok() && s.bus >= m.bus_count) {
          r.Fail(bus_at, Indexed("sensors", i, "bus"),
                 "bus " + std::to_string(s.bus) + " of " + std::to_string(m.bus_count));
        }
        r.Bytes(Indexed("sensors", i, "uid"), s.uid);
      }
      return m;
    }
    case MessageType::kSetMode: {
      SetMode m;
      m.sensor_mask = ReadMask(r, Field{"sensor_mask"});
      const std::size_t mode_at = r.at();
      m.opr_mode = r.U8(Field{"opr_mode"});
      if (r.ok() && m.opr_mode > kMaxOprMode) {
        r.Fail(mode_at, Field{"opr_mode"},
               "mode " + std::to_string(m.opr_mode) +
                   "; the BNO055's are 0 (CONFIG) ... 12 (NDOF), datasheet table 3-5");
      }
      const std::size_t rate_at = r.at();
      m.rate_hz = r.U16(Field{"rate_hz"});
      if (r.ok() && (m.rate_hz == 0 || m.rate_hz > kMaxRateHz)) {
        r.Fail(rate_at, Field{"rate_hz"},
               std::to_string(m.rate_hz) + " Hz; valid: 1 ... " + std::to_string(kMaxRateHz));
      }
      return m;
    }
    case MessageType::kGetCalib:
      return GetCalib{.sensor_id = ReadSensorId(r, Field{"sensor_id"})};
    case MessageType::kCalibBlob:
    case MessageType::kSetCalib: {
      CalibBlob m;
      m.sensor_id = ReadSensorId(r, Field{"sensor_id"});
      r.Bytes(Field{"uid"}, m.uid);
      r.Bytes(Field{"data"}, m.data);
      if (type == MessageType::kCalibBlob) return m;
      return SetCalib{.sensor_id = m.sensor_id, .uid = m.uid, .data = m.data};
    }
    case MessageType::kReset:
      return Reset{.sensor_mask = ReadMask(r, Field{"sensor_mask"})};
    case MessageType::kSync:
      return Sync{.host_time_ns = r.U64(Field{"host_time_ns"})};
    case MessageType::kAck: {
      Ack m;
      const std::size_t command_at = r.at();
      const std::uint8_t command = r.U8(Field{"command"});
      if (r.ok() && !SentByHost(command)) {
        char text[80];
        std::snprintf(text, sizeof text, "0x%02X is not a command (0x10, 0x11, 0x13, 0x16, 0x17)",
                      command);
        r.Fail(command_at, Field{"command"}, text);
      }
      m.command = static_cast<MessageType>(command);
      m.command_seq = r.U16(Field{"command_seq"});
      const std::size_t status_at = r.at();
      const std::uint8_t status = r.U8(Field{"status"});
      if (r.ok() && status > kMaxAckStatus) {
        r.Fail(
            status_at, Field{"status"},
            "status " + std::to_string(status) + "; valid: 0 ... " + std::to_string(kMaxAckStatus));
      }
      m.status = static_cast<AckStatus>(status);
      m.echo = r.U64(Field{"echo"});
      return m;
    }
  }
  return Sync{};
}

Decoded Error(FaultKind kind, std::size_t offset, std::string field, std::string why) {
  Decoded decoded;
  decoded.error = {.kind = kind,
                   .offset = offset,
                   .field = field,
                   .message = "frame byte " + std::to_string(offset) + " (" + field + "): " + why};
  return decoded;
}

}  // namespace

const char* TypeName(MessageType type) {
  switch (type) {
    case MessageType::kImuFrame:
      return "IMU_FRAME";
    case MessageType::kHubStatus:
      return "HUB_STATUS";
    case MessageType::kSetMode:
      return "SET_MODE";
    case MessageType::kGetCalib:
      return "GET_CALIB";
    case MessageType::kCalibBlob:
      return "CALIB_BLOB";
    case MessageType::kSetCalib:
      return "SET_CALIB";
    case MessageType::kReset:
      return "RESET";
    case MessageType::kSync:
      return "SYNC";
    case MessageType::kAck:
      return "ACK";
  }
  return "?";
}

const char* StatusName(AckStatus status) {
  switch (status) {
    case AckStatus::kOk:
      return "ok";
    case AckStatus::kBadArgument:
      return "bad argument";
    case AckStatus::kAbsent:
      return "sensor absent";
    case AckStatus::kBusError:
      return "bus error";
    case AckStatus::kWrongSensor:
      return "wrong sensor (uid)";
    case AckStatus::kBusy:
      return "busy";
  }
  return "?";
}

MessageType TypeOf(const Message& message) {
  static constexpr MessageType kTypes[] = {
      MessageType::kImuFrame, MessageType::kHubStatus, MessageType::kSetMode,
      MessageType::kGetCalib, MessageType::kCalibBlob, MessageType::kSetCalib,
      MessageType::kReset,    MessageType::kSync,      MessageType::kAck};
  return kTypes[message.index()];
}

bool ImuFrame::operator==(const ImuFrame& other) const {
  if (sample_counter != other.sample_counter || count != other.count) return false;
  for (std::size_t i = 0; i < count && i < kSensorCount; ++i) {
    if (entries[i] != other.entries[i]) return false;
  }
  return true;
}

bool HubStatus::operator==(const HubStatus& other) const {
  if (firmware != other.firmware || cycle_us != other.cycle_us ||
      reset_cause != other.reset_cause || bus_count != other.bus_count ||
      sensor_count != other.sensor_count) {
    return false;
  }
  for (std::size_t i = 0; i < bus_count && i < kMaxBuses; ++i) {
    if (buses[i] != other.buses[i]) return false;
  }
  for (std::size_t i = 0; i < sensor_count && i < kSensorCount; ++i) {
    if (sensors[i] != other.sensors[i]) return false;
  }
  return true;
}

std::string EncodeRaw(const Frame& frame, std::uint32_t crc_error) {
  const std::string payload = Payload(frame.message);
  std::string raw;
  raw.reserve(kHeaderSize + payload.size() + kCrcSize);
  PutU8(raw, kMagic);
  PutU8(raw, kVersionByte);
  PutU8(raw, static_cast<std::uint8_t>(TypeOf(frame.message)));
  PutU8(raw, frame.flags);
  PutU16(raw, frame.seq);
  PutU16(raw, static_cast<std::uint16_t>(payload.size()));
  PutU64(raw, frame.hub_time_us);
  raw += payload;
  PutU32(raw, framing::Crc32c(raw) ^ crc_error);
  return raw;
}

std::string EncodeSerial(const Frame& frame, std::uint32_t crc_error) {
  return framing::CobsEncode(EncodeRaw(frame, crc_error)) + std::string(1, '\0');
}

Decoded DecodeFrame(std::string_view raw, Sender sender) {
  const auto byte = [&raw](std::size_t at) { return framing::GetU8(raw, at); };
  if (raw.size() < kHeaderSize + kCrcSize) {
    return Error(FaultKind::kMalformed, raw.size(), "header",
                 "a frame of " + std::to_string(raw.size()) + " bytes (" + framing::HexPrefix(raw) +
                     "); a header and CRC take " + std::to_string(kHeaderSize + kCrcSize));
  }
  if (raw.size() > kMaxFrameSize) {
    return Error(FaultKind::kMalformed, kMaxFrameSize, "payload",
                 "a frame of " + std::to_string(raw.size()) + " bytes; at most " +
                     std::to_string(kMaxFrameSize) + " are sent");
  }
  const std::size_t crc_at = raw.size() - kCrcSize;
  const std::uint32_t sent = framing::GetU32(raw, crc_at);
  const std::uint32_t computed = framing::Crc32c(raw.substr(0, crc_at));
  if (sent != computed) {
    char numbers[48];
    std::snprintf(numbers, sizeof numbers, ": computed %08X, sent %08X", computed, sent);
    return Error(FaultKind::kBadChecksum, crc_at, "crc32c",
                 "bad checksum in frame " + framing::HexPrefix(raw) + numbers);
  }
  if (byte(0) != kMagic) {
    char text[48];
    std::snprintf(text, sizeof text, "0x%02X; an HHP frame starts with 0xB5", byte(0));
    return Error(FaultKind::kMalformed, 0, "magic", text);
  }
  const std::uint8_t version = byte(1);
  if ((version >> 4) != kProtocolMajor) {
    return Error(FaultKind::kMalformed, 1, "version",
                 "protocol " + std::to_string(version >> 4) + "." + std::to_string(version & 15) +
                     "; this end speaks " + std::to_string(kProtocolMajor) + ".x");
  }
  const std::uint8_t type = byte(2);
  if (!SentByHub(type) && !SentByHost(type)) {
    char text[96];
    std::snprintf(text, sizeof text,
                  "unknown type 0x%02X; valid: 0x01, 0x02, 0x12, 0x7F (hub), 0x10, 0x11, 0x13, "
                  "0x16, 0x17 (host)",
                  type);
    return Error(FaultKind::kMalformed, 2, "msg_type", text);
  }
  const bool from_hub = SentByHub(type);
  if (from_hub != (sender == Sender::kHub)) {
    return Error(FaultKind::kMalformed, 2, "msg_type",
                 std::string(TypeName(static_cast<MessageType>(type))) + ", which " +
                     (from_hub ? "the hub" : "the host") + " sends; this end takes the " +
                     (from_hub ? "host's" : "hub's") + " frames");
  }
  const std::size_t payload_len = framing::GetU16(raw, 6);
  if (kHeaderSize + payload_len != crc_at) {
    return Error(FaultKind::kMalformed, 6, "payload_len",
                 std::to_string(payload_len) + " bytes, but the frame holds " +
                     std::to_string(crc_at - kHeaderSize) + " between header and CRC");
  }
  Decoded decoded;
  decoded.frame.flags = byte(3);
  decoded.frame.seq = framing::GetU16(raw, 4);
  decoded.frame.hub_time_us = framing::GetU64(raw, 8);
  Reader reader(raw, kHeaderSize, crc_at, TypeName(static_cast<MessageType>(type)));
  decoded.frame.message = DecodePayload(static_cast<MessageType>(type), reader);
  // A newer minor version may append fields: its longer payload's tail is not read.
  if (reader.ok() && reader.at() != crc_at && (version & 15) <= kProtocolMinor) {
    reader.Fail(reader.at(), Field{"payload"},
                std::to_string(crc_at - reader.at()) + " bytes after the last field");
  }
  if (!reader.ok()) {
    decoded.error = reader.error();
    return decoded;
  }
  decoded.ok = true;
  return decoded;
}

// ---- The serial receiver. ----

void StreamReceiver::Feed(std::string_view bytes, std::vector<StreamEvent>& events) {
  for (const char c : bytes) {
    if (c == '\0') {
      ++offset_;
      if (pending_bytes_ > 0) End(events);
      continue;
    }
    if (pending_bytes_ == 0) start_ = offset_;
    ++offset_;
    ++pending_bytes_;
    if (pending_.size() <= kMaxEncodedSize) pending_.push_back(c);
  }
}

void StreamReceiver::End(std::vector<StreamEvent>& events) {
  const std::uint64_t bytes = pending_bytes_ + 1;  // the delimiter too
  const auto fault = [&](FaultKind kind, const std::string& message) {
    events.push_back(StreamFault{.kind = kind,
                                 .offset = start_,
                                 .bytes = bytes,
                                 .message = "byte " + std::to_string(start_) + ": " + message});
  };
  if (pending_bytes_ > kMaxEncodedSize) {
    fault(FaultKind::kGarbage,
          std::to_string(pending_bytes_) + " bytes without a 0x00, longer than any frame (" +
              std::to_string(kMaxEncodedSize) + "): " + framing::HexPrefix(pending_));
  } else if (const std::optional<std::string> raw = framing::CobsDecode(pending_); !raw) {
    fault(FaultKind::kMalformed, "frame " + framing::HexPrefix(pending_) + " is not COBS");
  } else if (Decoded decoded = DecodeFrame(*raw, sender_); !decoded.ok) {
    fault(decoded.error.kind, decoded.error.message);
  } else {
    events.push_back(ReceivedFrame{.offset = start_, .frame = std::move(decoded.frame)});
  }
  pending_.clear();
  pending_bytes_ = 0;
}

void StreamReceiver::Cut(const char* why, std::vector<StreamEvent>& events) {
  if (pending_bytes_ == 0) return;
  events.push_back(StreamFault{
      .kind = FaultKind::kTruncated,
      .offset = start_,
      .bytes = pending_bytes_,
      .message = "byte " + std::to_string(start_) + ": frame " + framing::HexPrefix(pending_) +
                 " of " + std::to_string(pending_bytes_) + " bytes cut short (" + why + ")"});
  pending_.clear();
  pending_bytes_ = 0;
}

void StreamReceiver::Gap(std::vector<StreamEvent>& events) { Cut("the link went quiet", events); }

void StreamReceiver::Restart(std::vector<StreamEvent>& events) {
  Cut("the link was lost", events);
  offset_ = 0;
}

// ---- Units. ----

SiReading ToSi(const SensorEntry& entry) {
  // The chip's registers in the units the hub's UNIT_SEL selects (0x00: m/s^2, dps), scaled as
  // hand/bno055 scales them: one table of scales.
  const bno055::Scales scales = bno055::ScalesFor(bno055::kUnitSelDriver, bno055::kGyrLsbPerDps);
  SiReading si;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    si.specific_force[axis] = entry.acc[axis] / scales.acc_lsb_per_m_s2;
    si.angular_velocity[axis] = entry.gyr[axis] / scales.gyr_lsb_per_rad_s;
    si.magnetic_field[axis] = entry.mag[axis] / bno055::kMagLsbPerUt;
  }
  for (std::size_t i = 0; i < 4; ++i) si.orientation[i] = entry.quat[i] / bno055::kQuaLsb;
  return si;
}

}  // namespace plexus::hand::hub
