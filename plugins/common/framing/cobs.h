// File: common/framing/cobs.h
//
// Consistent Overhead Byte Stuffing (Cheshire and Baker, "Consistent overhead byte stuffing",
// IEEE/ACM Trans. Networking 7(2), 1999): a frame rewritten without any 0x00, so that a 0x00 can
// end it on a byte stream. One code byte per run of at most 254 non-zero bytes: the encoded
// frame is at most ceil(n / 254) bytes longer. Every framed protocol of the plugins uses this
// one (the neck's IMU, the hand's sensor hub).
//
// Example:
//   std::string wire = framing::CobsEncode(frame) + std::string(1, '\0');
//   std::optional<std::string> frame = framing::CobsDecode(wire_without_its_0x00);
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace plexus::framing {

// `bytes` without any 0x00 (the delimiter is not added).
std::string CobsEncode(std::string_view bytes);
// The inverse of CobsEncode on `encoded` (no 0x00 in it); nullopt when a code byte is 0x00 or
// runs past the end.
std::optional<std::string> CobsDecode(std::string_view encoded);
// The longest CobsEncode(bytes) for `size` bytes.
constexpr std::size_t CobsMaxEncodedSize(std::size_t size) { return size + size / 254 + 1; }

}  // namespace plexus::framing
