// File: common/framing/little_endian.h
//
// The little-endian fields of the plugins' binary wire formats (the neck's IMU frames, the hand's
// sensor-hub frames and valve-terminal datagrams), written once for all of them. Writers append
// to a frame being built; readers take a field at an offset the caller has already checked lies
// inside the bytes (each protocol's decoder names the field and offset it refuses, so the range
// check stays there).
//
// Example:
//   std::string frame;
//   framing::PutU16(frame, seq);
//   const std::uint16_t seq = framing::GetU16(frame, 0);
#pragma once

#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace plexus::framing {

template <std::unsigned_integral T>
void PutLittleEndian(std::string& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<char>(static_cast<std::uint8_t>(value >> (8 * i))));
  }
}
inline void PutU8(std::string& out, std::uint8_t value) { PutLittleEndian(out, value); }
inline void PutU16(std::string& out, std::uint16_t value) { PutLittleEndian(out, value); }
inline void PutU32(std::string& out, std::uint32_t value) { PutLittleEndian(out, value); }
inline void PutU64(std::string& out, std::uint64_t value) { PutLittleEndian(out, value); }
// IEEE 754 binary32, as its bits.
inline void PutF32(std::string& out, float value) {
  PutLittleEndian(out, std::bit_cast<std::uint32_t>(value));
}

// The sizeof(T) bytes at `at`; the caller guarantees at + sizeof(T) <= bytes.size().
template <std::unsigned_integral T>
T GetLittleEndian(std::string_view bytes, std::size_t at) {
  T value = 0;
  for (std::size_t i = sizeof(T); i-- > 0;) {
    value = static_cast<T>((value << 8) | static_cast<std::uint8_t>(bytes[at + i]));
  }
  return value;
}
inline std::uint8_t GetU8(std::string_view bytes, std::size_t at) {
  return GetLittleEndian<std::uint8_t>(bytes, at);
}
inline std::uint16_t GetU16(std::string_view bytes, std::size_t at) {
  return GetLittleEndian<std::uint16_t>(bytes, at);
}
inline std::uint32_t GetU32(std::string_view bytes, std::size_t at) {
  return GetLittleEndian<std::uint32_t>(bytes, at);
}
inline std::uint64_t GetU64(std::string_view bytes, std::size_t at) {
  return GetLittleEndian<std::uint64_t>(bytes, at);
}
inline float GetF32(std::string_view bytes, std::size_t at) {
  return std::bit_cast<float>(GetU32(bytes, at));
}

// The first `shown` bytes in hex ("B5 10 01 ..."), for error messages about a frame.
std::string HexPrefix(std::string_view bytes, std::size_t shown = 12);

}  // namespace plexus::framing
