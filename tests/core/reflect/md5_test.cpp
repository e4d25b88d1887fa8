// reflect/md5.h: the RFC's test suite, and Fast DDS' own MD5 (what key hashes were computed with
// before) on every length across the padding's block boundaries.
#include "reflect/md5.h"

#include <fastrtps/utils/md5.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace plexus::reflect {
namespace {

std::string Hex(const std::array<std::uint8_t, 16>& digest) {
  std::string text;
  for (std::uint8_t byte : digest) {
    char pair[3];
    std::snprintf(pair, sizeof pair, "%02x", byte);
    text += pair;
  }
  return text;
}

std::string Md5Hex(const std::string& text) {
  return Hex(Md5({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}));
}

// RFC 1321, A.5.
TEST(Md5, GivesTheDigestsOfTheRfcTestSuite) {
  EXPECT_EQ(Md5Hex(""), "d41d8cd98f00b204e9800998ecf8427e");
  EXPECT_EQ(Md5Hex("a"), "0cc175b9c0f1b6a831c399e269772661");
  EXPECT_EQ(Md5Hex("abc"), "900150983cd24fb0d6963f7d28e17f72");
  EXPECT_EQ(Md5Hex("message digest"), "f96b697d7cb7938d525a2f31aaf161d0");
  EXPECT_EQ(Md5Hex("abcdefghijklmnopqrstuvwxyz"), "c3fcd3d76192e4007dfb496cca67e13b");
  EXPECT_EQ(Md5Hex("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"),
            "d174ab98d277d9f5a5611c2c9f419d9f");
  EXPECT_EQ(Md5Hex("1234567890123456789012345678901234567890123456789012345678901234567890123456"
                   "7890"),
            "57edf4a22be3c955ac49da2e2107b67a");
}

// Lengths 0 to 200 cover a tail that fits the length field (up to 55 bytes), one that does not
// (56 to 63), whole blocks and several blocks.
TEST(Md5, AgreesWithFastDdsOnEveryLengthAcrossTheBlockBoundaries) {
  std::vector<std::uint8_t> bytes;
  for (std::size_t length = 0; length <= 200; ++length) {
    MD5 theirs;
    theirs.init();
    theirs.update(bytes.data(), static_cast<unsigned int>(bytes.size()));
    theirs.finalize();
    std::array<std::uint8_t, 16> expected;
    std::copy(theirs.digest, theirs.digest + 16, expected.begin());
    EXPECT_EQ(Hex(Md5(bytes)), Hex(expected)) << "length " << length;
    bytes.push_back(static_cast<std::uint8_t>(length * 37 + 11));
  }
}

}  // namespace
}  // namespace plexus::reflect
