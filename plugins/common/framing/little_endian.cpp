#include "common/framing/little_endian.h"

#include <cstdio>

namespace plexus::framing {

std::string HexPrefix(std::string_view bytes, std::size_t shown) {
  std::string text;
  char digits[4];
  for (std::size_t i = 0; i < bytes.size() && i < shown; ++i) {
    std::snprintf(digits, sizeof digits, i == 0 ? "%02X" : " %02X", GetU8(bytes, i));
    text += digits;
  }
  if (bytes.size() > shown) text += " ...";
  return text;
}

}  // namespace plexus::framing
