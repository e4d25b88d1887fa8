#include "common/framing/cobs.h"

#include <cstdint>

namespace plexus::framing {

std::string CobsEncode(std::string_view bytes) {
  std::string out;
  out.reserve(CobsMaxEncodedSize(bytes.size()));
  std::size_t code_at = 0;
  out.push_back('\0');  // the first run's code, filled in below
  std::uint8_t code = 1;
  for (const char c : bytes) {
    if (c != '\0') {
      out.push_back(c);
      ++code;
    }
    if (c == '\0' || code == 0xFF) {
      out[code_at] = static_cast<char>(code);
      code_at = out.size();
      out.push_back('\0');
      code = 1;
    }
  }
  out[code_at] = static_cast<char>(code);
  return out;
}

std::optional<std::string> CobsDecode(std::string_view encoded) {
  std::string decoded;
  decoded.reserve(encoded.size());
  std::size_t at = 0;
  while (at < encoded.size()) {
    const std::size_t code = static_cast<std::uint8_t>(encoded[at]);
    if (code == 0 || at + code > encoded.size()) return std::nullopt;
    decoded.append(encoded.substr(at + 1, code - 1));
    at += code;
    // A run of 254 ends without a zero: the next code byte starts a new run.
    if (code < 0xFF && at < encoded.size()) decoded.push_back('\0');
  }
  return decoded;
}

}  // namespace plexus::framing
