#include "common/framing/little_endian.h"

#include <gtest/gtest.h>

#include <limits>

namespace plexus::framing {
namespace {

TEST(LittleEndian, WritesTheLeastSignificantByteFirst) {
  std::string out;
  PutU8(out, 0x01);
  PutU16(out, 0x0302);
  PutU32(out, 0x07060504u);
  PutU64(out, 0x0F0E0D0C0B0A0908ull);
  ASSERT_EQ(out.size(), 15u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(static_cast<std::uint8_t>(out[i]), i + 1) << "byte " << i;
  }
}

TEST(LittleEndian, ReadsWhatItWrote) {
  std::string out = "xx";  // fields at an offset, as in a frame after its header
  PutU16(out, 0xBEEF);
  PutU32(out, 0xDEADBEEFu);
  PutU64(out, std::numeric_limits<std::uint64_t>::max() - 1);
  PutF32(out, -1.5F);
  EXPECT_EQ(GetU8(out, 2), 0xEF);
  EXPECT_EQ(GetU16(out, 2), 0xBEEF);
  EXPECT_EQ(GetU32(out, 4), 0xDEADBEEFu);
  EXPECT_EQ(GetU64(out, 8), std::numeric_limits<std::uint64_t>::max() - 1);
  EXPECT_EQ(GetF32(out, 16), -1.5F);
}

TEST(LittleEndian, AFloatIsItsIeeeBits) {
  std::string out;
  PutF32(out, 1.0F);  // 0x3F800000
  EXPECT_EQ(GetU32(out, 0), 0x3F800000u);
}

TEST(HexPrefix, ShowsTheFirstBytesAndMarksTheRest) {
  EXPECT_EQ(HexPrefix(std::string_view("\xB5\x10\x01", 3)), "B5 10 01");
  EXPECT_EQ(HexPrefix(""), "");
  EXPECT_EQ(HexPrefix(std::string(13, '\xff')), "FF FF FF FF FF FF FF FF FF FF FF FF ...");
  EXPECT_EQ(HexPrefix("abc", 2), "61 62 ...");
}

}  // namespace
}  // namespace plexus::framing
