#include "reflect/utf8.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace plexus::reflect {
namespace {

using ::testing::ElementsAre;

TEST(Utf8, EncodesEachLengthAndDecodesItBack) {
  std::string text;
  for (std::uint32_t code_point : {0x41u, 0xDFu, 0x20ACu, 0x1F600u}) {
    ASSERT_TRUE(AppendUtf8(code_point, text)) << code_point;
  }
  EXPECT_EQ(text, "A\xC3\x9F\xE2\x82\xAC\xF0\x9F\x98\x80");
  std::vector<std::uint32_t> code_points;
  ASSERT_TRUE(DecodeUtf8(text, code_points));
  EXPECT_THAT(code_points, ElementsAre(0x41u, 0xDFu, 0x20ACu, 0x1F600u));
}

TEST(Utf8, SurrogatesAndValuesAboveU10FFFFAreNoCodePoints) {
  std::string text;
  EXPECT_FALSE(AppendUtf8(0xD800, text));
  EXPECT_FALSE(AppendUtf8(0x110000, text));
  EXPECT_TRUE(text.empty());
  EXPECT_TRUE(IsCodePoint(0x10FFFF));
  EXPECT_FALSE(IsCodePoint(0xDFFF));
}

// Each malformed sequence is refused at the offset where it starts.
TEST(Utf8, MalformedTextNamesTheOffsetOfItsFirstBadSequence) {
  struct Case {
    std::string text;
    std::size_t offset;
  };
  const std::vector<Case> cases = {
      {"ab\xFF", 2},            // no lead byte
      {"a\x80", 1},             // a continuation without a lead
      {"a\xC3", 1},             // cut short
      {"\xC3(", 0},             // a lead without its continuation
      {"xy\xC0\xAF", 2},        // overlong "/"
      {"\xED\xA0\x80", 0},      // the surrogate U+D800
      {"\xF4\x90\x80\x80", 0},  // U+110000
  };
  for (const Case& c : cases) {
    std::vector<std::uint32_t> code_points;
    std::size_t offset = 99;
    EXPECT_FALSE(DecodeUtf8(c.text, code_points, &offset)) << c.text;
    EXPECT_EQ(offset, c.offset) << c.text;
  }
}

}  // namespace
}  // namespace plexus::reflect
