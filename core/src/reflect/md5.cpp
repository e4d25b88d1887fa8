#include "reflect/md5.h"

// libmd (Debian's libmd-dev): the BSD message digest functions.
#include <md5.h>

namespace plexus::reflect {

std::array<std::uint8_t, 16> Md5(std::span<const std::uint8_t> bytes) {
  static_assert(MD5_DIGEST_LENGTH == 16);
  MD5_CTX context;
  MD5Init(&context);
  MD5Update(&context, bytes.data(), bytes.size());
  std::array<std::uint8_t, 16> digest{};
  MD5Final(digest.data(), &context);
  return digest;
}

}  // namespace plexus::reflect
