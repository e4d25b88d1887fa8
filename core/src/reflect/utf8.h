// UTF-8 for the wide IDL types: a wchar or wstring travels in CDR as 32-bit code units (Fast CDR
// writes wchar_t so, UTF-32 on Linux) and is held in a reflect::Value as UTF-8 (value.h). The
// CDR decoder and encoder convert between them; the sample text reader refuses text they could
// not encode.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace plexus::reflect {

// A Unicode scalar value: at most U+10FFFF, and no surrogate.
bool IsCodePoint(std::uint32_t value);

// Appends `code_point` to `out` as UTF-8; false (nothing appended) when it is no code point.
bool AppendUtf8(std::uint32_t code_point, std::string& out);

// Appends the code points of `text` to `code_points`; false for malformed UTF-8 (overlong forms,
// surrogates and truncated sequences included), with `*bad_offset` (when given) the offset of
// the first byte of the sequence that is malformed.
bool DecodeUtf8(std::string_view text, std::vector<std::uint32_t>& code_points,
                std::size_t* bad_offset = nullptr);

}  // namespace plexus::reflect
