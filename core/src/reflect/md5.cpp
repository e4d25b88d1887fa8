#include "reflect/md5.h"

#include <cmath>
#include <cstddef>
#include <vector>

namespace plexus::reflect {

namespace {

// Per-round shift amounts and the constants floor(|sin(i + 1)| * 2^32) (RFC 1321, 3.4).
constexpr std::array<int, 16> kShifts = {7, 12, 17, 22, 5, 9, 14, 20, 4, 11, 16, 23, 6, 10, 15, 21};

const std::array<std::uint32_t, 64>& SineTable() {
  static const std::array<std::uint32_t, 64> table = [] {
    std::array<std::uint32_t, 64> values{};
    for (std::size_t i = 0; i < values.size(); ++i) {
      values[i] = static_cast<std::uint32_t>(std::fabs(std::sin(static_cast<double>(i + 1))) *
                                             4294967296.0);
    }
    return values;
  }();
  return table;
}

std::uint32_t RotateLeft(std::uint32_t value, int bits) {
  return (value << bits) | (value >> (32 - bits));
}

std::uint32_t LittleEndianWord(const std::uint8_t* bytes) {
  return static_cast<std::uint32_t>(bytes[0]) | static_cast<std::uint32_t>(bytes[1]) << 8 |
         static_cast<std::uint32_t>(bytes[2]) << 16 | static_cast<std::uint32_t>(bytes[3]) << 24;
}

void ProcessBlock(const std::uint8_t* block, std::array<std::uint32_t, 4>& state) {
  const std::array<std::uint32_t, 64>& sines = SineTable();
  std::array<std::uint32_t, 16> words;
  for (std::size_t j = 0; j < words.size(); ++j) words[j] = LittleEndianWord(block + 4 * j);
  std::uint32_t a = state[0], b = state[1], c = state[2], d = state[3];
  for (std::size_t i = 0; i < 64; ++i) {
    std::uint32_t mixed;
    std::size_t word;
    if (i < 16) {
      mixed = (b & c) | (~b & d);
      word = i;
    } else if (i < 32) {
      mixed = (d & b) | (~d & c);
      word = (5 * i + 1) % 16;
    } else if (i < 48) {
      mixed = b ^ c ^ d;
      word = (3 * i + 5) % 16;
    } else {
      mixed = c ^ (b | ~d);
      word = (7 * i) % 16;
    }
    mixed += a + sines[i] + words[word];
    a = d;
    d = c;
    c = b;
    b += RotateLeft(mixed, kShifts[(i / 16) * 4 + i % 4]);
  }
  state[0] += a;
  state[1] += b;
  state[2] += c;
  state[3] += d;
}

}  // namespace

std::array<std::uint8_t, 16> Md5(std::span<const std::uint8_t> bytes) {
  std::array<std::uint32_t, 4> state = {0x67452301, 0xefcdab89, 0x98badcfe, 0x10325476};
  const std::size_t whole_blocks = bytes.size() / 64;
  for (std::size_t i = 0; i < whole_blocks; ++i) ProcessBlock(bytes.data() + 64 * i, state);
  // The rest, a 0x80 byte, zeros up to 56 mod 64, and the length in bits (little-endian).
  std::vector<std::uint8_t> tail(bytes.begin() + static_cast<std::ptrdiff_t>(64 * whole_blocks),
                                 bytes.end());
  tail.push_back(0x80);
  while (tail.size() % 64 != 56) tail.push_back(0);
  const std::uint64_t bits = static_cast<std::uint64_t>(bytes.size()) * 8;
  for (int i = 0; i < 8; ++i) tail.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
  for (std::size_t offset = 0; offset < tail.size(); offset += 64) {
    ProcessBlock(tail.data() + offset, state);
  }
  std::array<std::uint8_t, 16> digest;
  for (std::size_t i = 0; i < 16; ++i) {
    digest[i] = static_cast<std::uint8_t>(state[i / 4] >> (8 * (i % 4)));
  }
  return digest;
}

}  // namespace plexus::reflect
