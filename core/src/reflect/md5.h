// File: reflect/md5.h
//
// MD5 (RFC 1321) of a byte string: what a DDS key hash is for a key longer than 16 bytes
// (reflect/key_hash.h). From libmd rather than Fast DDS' fastrtps/utils/md5.h, so that
// libplexus_reflect, which plugins link, does not load Fast DDS for four functions. Not for
// anything that needs a secure hash.
//
// Example:
//   std::array<std::uint8_t, 16> digest = reflect::Md5(key_bytes);  // key_bytes: a byte span
#pragma once

#include <array>
#include <cstdint>
#include <span>

namespace plexus::reflect {

std::array<std::uint8_t, 16> Md5(std::span<const std::uint8_t> bytes);

}  // namespace plexus::reflect
