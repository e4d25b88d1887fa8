#include "common/framing/crc32c.h"

#include <gtest/gtest.h>

namespace plexus::framing {
namespace {

TEST(Crc32c, IsCastagnoli) {
  EXPECT_EQ(Crc32c("123456789"), 0xE3069283u);  // the catalogue's check value (CRC-32/ISCSI)
  EXPECT_EQ(Crc32c(""), 0u);
  // RFC 3720 B.4: 32 bytes of zeros.
  EXPECT_EQ(Crc32c(std::string_view(
                "\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0", 32)),
            0x8A9136AAu);
  static_assert(Crc32c("123456789") == 0xE3069283u);
}

TEST(Crc32c, ContinuesAcrossPieces) {
  EXPECT_EQ(Crc32c("6789", Crc32c("12345")), Crc32c("123456789"));
}

}  // namespace
}  // namespace plexus::framing
