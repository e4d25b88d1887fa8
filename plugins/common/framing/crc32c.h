// File: common/framing/crc32c.h
//
// CRC-32C (Castagnoli, Braeutigam and Herrmann, "Optimization of cyclic redundancy-check codes
// with 24 and 32 parity bits", IEEE Trans. Communications 41(6), 1993): polynomial 0x1EDC6F41,
// reflected (0x82F63B78), initial 0xFFFFFFFF, final XOR 0xFFFFFFFF; "123456789" gives 0xE3069283
// (the check value of the CRC catalogue's CRC-32/ISCSI). Hamming distance 6 up to 5243 bits, so
// better than CRC-32 (IEEE) on frames of a few hundred bytes; iSCSI, ext4 and SCTP use it.
#pragma once

#include <cstdint>
#include <string_view>

namespace plexus::framing {

// Bitwise (no table): a few hundred bytes per frame at 100 Hz cost microseconds.
constexpr std::uint32_t Crc32c(std::string_view bytes, std::uint32_t crc = 0) {
  crc = ~crc;
  for (const char c : bytes) {
    crc ^= static_cast<std::uint8_t>(c);
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0x82F63B78u & (0u - (crc & 1u)));
  }
  return ~crc;
}

}  // namespace plexus::framing
