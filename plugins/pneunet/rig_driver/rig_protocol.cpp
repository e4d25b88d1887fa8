#include "pneunet/rig_driver/rig_protocol.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace plexus::pneunet::rig {

namespace {

// How much of a garbage run a message quotes.
constexpr std::size_t kQuotedGarbage = 16;

// `bytes` in double quotes, printable ASCII as itself and anything else escaped, so that a message
// shows exactly what came over the wire.
std::string Quote(std::string_view bytes, bool more = false) {
  std::string quoted = "\"";
  for (const char c : bytes) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (c == '\r') {
      quoted += "\\r";
    } else if (c == '\n') {
      quoted += "\\n";
    } else if (byte < 0x20 || byte > 0x7e) {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", byte);
      quoted += escaped;
    } else {
      quoted += c;
    }
  }
  quoted += more ? "...\"" : "\"";
  return quoted;
}

std::string At(std::uint64_t offset) { return "byte " + std::to_string(offset) + ": "; }

std::optional<std::uint32_t> ParseDecimal(std::string_view text) {
  if (text.empty() || text.size() > 10) return std::nullopt;
  std::uint64_t value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (value > UINT32_MAX) return std::nullopt;
  return static_cast<std::uint32_t>(value);
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// A frame type's layout: its letter, the names of its numeric fields and their largest values.
struct Layout {
  char type;
  const char* what;
  std::array<const char*, 4> fields;
  std::array<std::uint32_t, 4> max;
  std::size_t count;
};

constexpr Layout kReadingLayout{'S',
                                "a reading",
                                {"seq", "board_ms", "adc", "duty_permille"},
                                {UINT32_MAX, UINT32_MAX, kAdcMax, kDutyFullScale},
                                4};
constexpr Layout kHelloLayout{
    'H', "a hello", {"firmware", "reset_cause"}, {UINT32_MAX, UINT32_MAX}, 2};
constexpr Layout kDutyLayout{
    'D', "a duty command", {"seq", "duty_permille"}, {UINT32_MAX, kDutyFullScale}, 2};

std::string Usage(const Layout& layout) {
  std::string usage = std::string("$") + layout.type;
  for (std::size_t i = 0; i < layout.count; ++i) {
    usage += std::string(",<") + layout.fields[i] + ">";
  }
  return usage + "*HH";
}

// Parses one complete line (from '$', without its terminator) or says what is wrong with it.
StreamEvent ParseLine(std::string_view line, std::uint64_t offset, Receiver receiver) {
  const auto fault = [&](FaultKind kind, std::string why) -> StreamEvent {
    return StreamFault{
        .kind = kind, .offset = offset, .bytes = line.size(), .message = At(offset) + why};
  };
  const std::size_t star = line.find('*');
  if (star == std::string_view::npos) {
    return fault(FaultKind::kMalformed,
                 "no checksum in " + Quote(line) + ": a line ends in *HH (two hex digits)");
  }
  const std::string_view digits = line.substr(star + 1);
  if (digits.size() != 2 || HexDigit(digits[0]) < 0 || HexDigit(digits[1]) < 0) {
    return fault(FaultKind::kMalformed, "checksum " + Quote(line.substr(star)) + " in " +
                                            Quote(line) + " is not * and two hex digits");
  }
  const std::string_view payload = line.substr(1, star - 1);
  const auto sent = static_cast<std::uint8_t>(HexDigit(digits[0]) * 16 + HexDigit(digits[1]));
  if (const std::uint8_t computed = Checksum(payload); computed != sent) {
    char hex[3];
    std::snprintf(hex, sizeof hex, "%02X", computed);
    return fault(FaultKind::kBadChecksum,
                 "bad checksum in " + Quote(line) + ": the line gives " + hex);
  }

  const std::string_view type = payload.substr(0, payload.find(','));
  const Layout* layout = nullptr;
  for (const Layout* candidate : receiver == Receiver::kHost
                                     ? std::array<const Layout*, 2>{&kReadingLayout, &kHelloLayout}
                                     : std::array<const Layout*, 2>{&kDutyLayout, nullptr}) {
    if (candidate != nullptr && type.size() == 1 && type[0] == candidate->type) layout = candidate;
  }
  if (layout == nullptr) {
    return fault(
        FaultKind::kMalformed,
        "unknown line type " + Quote(type) + " in " + Quote(line) +
            (receiver == Receiver::kHost ? " (the board sends S or H)" : " (the host sends D)"));
  }
  std::array<std::uint32_t, 4> values{};
  std::size_t count = 0;
  std::string_view rest = payload.substr(type.size());
  while (!rest.empty()) {
    rest.remove_prefix(1);  // the ','
    const std::string_view field = rest.substr(0, rest.find(','));
    rest.remove_prefix(field.size());
    if (count < layout->count) {
      const std::optional<std::uint32_t> value = ParseDecimal(field);
      if (!value || *value > layout->max[count]) {
        return fault(FaultKind::kMalformed, std::string(layout->fields[count]) + " " +
                                                Quote(field) + " in " + Quote(line) +
                                                " is not a whole number from 0 to " +
                                                std::to_string(layout->max[count]));
      }
      values[count] = *value;
    }
    ++count;
  }
  if (count != layout->count) {
    return fault(FaultKind::kMalformed, Quote(line) + " has " + std::to_string(count) +
                                            " fields; " + layout->what + " has " +
                                            std::to_string(layout->count) + ": " + Usage(*layout));
  }
  Frame frame;
  switch (layout->type) {
    case 'S':
      frame = Reading{
          .seq = values[0], .board_ms = values[1], .adc = values[2], .duty_permille = values[3]};
      break;
    case 'H':
      frame = Hello{.firmware = values[0], .reset_cause = values[1]};
      break;
    default:
      frame = DutyCommand{.seq = values[0], .duty_permille = values[1]};
      break;
  }
  return ReceivedFrame{.offset = offset, .frame = frame};
}

}  // namespace

std::uint8_t Checksum(std::string_view payload) {
  std::uint8_t sum = 0;
  for (const char c : payload) sum ^= static_cast<std::uint8_t>(c);
  return sum;
}

std::string Encode(const Frame& frame) {
  char payload[kMaxLineLength];
  if (const auto* reading = std::get_if<Reading>(&frame)) {
    std::snprintf(payload, sizeof payload, "S,%" PRIu32 ",%" PRIu32 ",%" PRIu32 ",%" PRIu32,
                  reading->seq, reading->board_ms, reading->adc, reading->duty_permille);
  } else if (const auto* hello = std::get_if<Hello>(&frame)) {
    std::snprintf(payload, sizeof payload, "H,%" PRIu32 ",%" PRIu32, hello->firmware,
                  hello->reset_cause);
  } else {
    const auto& command = std::get<DutyCommand>(frame);
    std::snprintf(payload, sizeof payload, "D,%" PRIu32 ",%" PRIu32, command.seq,
                  command.duty_permille);
  }
  char line[sizeof payload + 5];  // '$', '*', two digits, '\n'; longer than any frame
  std::snprintf(line, sizeof line, "$%s*%02X\n", payload, Checksum(payload));
  return line;
}

void LineFramer::Feed(std::string_view bytes, std::vector<StreamEvent>& events) {
  for (const char c : bytes) {
    if (c == '$') {
      if (state_ == State::kInLine) {
        ReportTruncated("a new line starts at byte " + std::to_string(offset_), events);
      }
      EndGarbage(events);
      state_ = State::kInLine;
      start_ = offset_;
      line_.assign(1, c);
    } else if (state_ == State::kInLine) {
      if (c == '\n') {
        EndLine(events);
      } else if (line_.size() < kMaxLineLength || (c == '\r' && line_.size() == kMaxLineLength)) {
        line_ += c;  // a '\r' may sit beyond the limit, in front of its '\n'
      } else {
        events.push_back(StreamFault{
            .kind = FaultKind::kTruncated,
            .offset = start_,
            .bytes = line_.size(),
            .message =
                At(start_) + "line longer than " + std::to_string(kMaxLineLength) +
                " bytes: " + Quote(std::string_view(line_).substr(0, kQuotedGarbage), true)});
        // The rest of it, up to the next line, is garbage and reported as such.
        state_ = State::kBetweenLines;
        start_ = offset_;
        garbage_.assign(1, c);
        garbage_bytes_ = 1;
      }
    } else if (c == '\r' || c == '\n') {
      EndGarbage(events);
    } else {
      if (garbage_bytes_ == 0) start_ = offset_;
      if (garbage_.size() < kQuotedGarbage) garbage_ += c;
      ++garbage_bytes_;
    }
    ++offset_;
  }
  EndGarbage(events);
}

void LineFramer::Restart(std::vector<StreamEvent>& events) {
  if (state_ == State::kInLine) ReportTruncated("the link was lost", events);
  EndGarbage(events);
  state_ = State::kBetweenLines;
  offset_ = 0;
}

void LineFramer::EndGarbage(std::vector<StreamEvent>& events) {
  if (garbage_bytes_ == 0) return;
  events.push_back(StreamFault{
      .kind = FaultKind::kGarbage,
      .offset = start_,
      .bytes = garbage_bytes_,
      .message = At(start_) + std::to_string(garbage_bytes_) +
                 " bytes outside any line: " + Quote(garbage_, garbage_bytes_ > garbage_.size())});
  garbage_.clear();
  garbage_bytes_ = 0;
}

void LineFramer::EndLine(std::vector<StreamEvent>& events) {
  std::string_view line = line_;
  if (line.back() == '\r') line.remove_suffix(1);
  // The '\n' (and a '\r') belong to the line: a fault discards them with it.
  StreamEvent event = ParseLine(line, start_, receiver_);
  if (auto* fault = std::get_if<StreamFault>(&event)) fault->bytes = line_.size() + 1;
  events.push_back(std::move(event));
  state_ = State::kBetweenLines;
}

void LineFramer::ReportTruncated(const std::string& reason, std::vector<StreamEvent>& events) {
  events.push_back(
      StreamFault{.kind = FaultKind::kTruncated,
                  .offset = start_,
                  .bytes = line_.size(),
                  .message = At(start_) + "truncated line " + Quote(line_) + " (" + reason + ")"});
  state_ = State::kBetweenLines;
}

double AdcToOhms(std::uint32_t adc, const Divider& divider) {
  const double code = static_cast<double>(std::min(adc, kAdcMax));
  const double pin = (code + 0.5) / 1024.0 * divider.reference;
  if (pin >= divider.supply) return 0.0;
  return divider.resistor * (divider.supply - pin) / pin;
}

std::uint32_t OhmsToAdc(double ohms, const Divider& divider) {
  const double pin = divider.supply * divider.resistor / (std::max(ohms, 0.0) + divider.resistor);
  const double code = std::floor(pin / divider.reference * 1024.0);
  return static_cast<std::uint32_t>(std::clamp(code, 0.0, static_cast<double>(kAdcMax)));
}

}  // namespace plexus::pneunet::rig
