#include "common/framing/cobs.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace plexus::framing {
namespace {

std::string Bytes(std::initializer_list<int> values) {
  std::string out;
  for (const int value : values) out.push_back(static_cast<char>(value));
  return out;
}

TEST(Cobs, EncodesTheReferenceExamples) {
  // Cheshire and Baker's scheme as its usual examples give it.
  EXPECT_EQ(CobsEncode(Bytes({0x00})), Bytes({0x01, 0x01}));
  EXPECT_EQ(CobsEncode(Bytes({0x00, 0x00})), Bytes({0x01, 0x01, 0x01}));
  EXPECT_EQ(CobsEncode(Bytes({0x11, 0x22, 0x00, 0x33})), Bytes({0x03, 0x11, 0x22, 0x02, 0x33}));
  EXPECT_EQ(CobsEncode(Bytes({0x11, 0x22, 0x33, 0x44})), Bytes({0x05, 0x11, 0x22, 0x33, 0x44}));
  EXPECT_EQ(CobsEncode(Bytes({0x11, 0x00, 0x00, 0x00})), Bytes({0x02, 0x11, 0x01, 0x01, 0x01}));
}

TEST(Cobs, SplitsRunsOf254) {
  const std::string run(254, '\x07');
  const std::string encoded = CobsEncode(run);
  ASSERT_EQ(encoded.size(), 256u);
  EXPECT_EQ(static_cast<std::uint8_t>(encoded[0]), 0xFF);
  EXPECT_EQ(encoded.back(), '\x01');
  EXPECT_EQ(CobsDecode(encoded), run);
}

TEST(Cobs, DecodesWhatItEncodes) {
  std::mt19937 random(15);
  for (int trial = 0; trial < 200; ++trial) {
    std::string bytes(random() % 700, '\0');
    for (char& c : bytes) c = static_cast<char>(random() % 4 == 0 ? 0 : random());
    const std::string encoded = CobsEncode(bytes);
    EXPECT_EQ(encoded.find('\0'), std::string::npos);
    EXPECT_LE(encoded.size(), CobsMaxEncodedSize(bytes.size()));
    EXPECT_EQ(CobsDecode(encoded), bytes);
  }
}

TEST(Cobs, RefusesACodeThatRunsPastTheEnd) {
  EXPECT_EQ(CobsDecode(Bytes({0x05, 0x11, 0x22})), std::nullopt);
  EXPECT_EQ(CobsDecode(Bytes({0x02, 0x11, 0x00, 0x01})), std::nullopt);  // a 0x00 code
  EXPECT_EQ(CobsDecode(""), std::string());
}

}  // namespace
}  // namespace plexus::framing
