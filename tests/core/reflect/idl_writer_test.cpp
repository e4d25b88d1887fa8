#include "reflect/idl_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "reflect/idl_parser.h"
#include "reflect_test_util.h"

namespace plexus::reflect {
namespace {

using ::testing::HasSubstr;
using testing::LinkedType;
using testing::LinkedTypes;
using testing::ParseValid;

// "" when the two type trees are equal in everything but their source locations, else where
// they first differ.
std::string StructuralDifference(const Type& a, const Type& b, const std::string& where) {
  auto differ = [&](const std::string& what) { return where + ": " + what + " differs"; };
  if (a.kind != b.kind) return differ("kind");
  if (a.name != b.name) return differ("name (" + a.name + " vs " + b.name + ")");
  if (a.primitive != b.primitive) return differ("primitive");
  if (a.wide != b.wide) return differ("wide");
  if (a.bound != b.bound) return differ("bound");
  if (a.length != b.length) return differ("length");
  if (a.extensibility != b.extensibility) return differ("extensibility");
  if ((a.element == nullptr) != (b.element == nullptr)) return differ("element");
  if (a.element != nullptr) {
    std::string difference = StructuralDifference(*a.element, *b.element, where + " element");
    if (!difference.empty()) return difference;
  }
  if ((a.base == nullptr) != (b.base == nullptr)) return differ("base");
  if (a.base != nullptr) {
    std::string difference = StructuralDifference(*a.base, *b.base, where + " base");
    if (!difference.empty()) return difference;
  }
  if (a.members.size() != b.members.size()) return differ("member count");
  for (std::size_t i = 0; i < a.members.size(); ++i) {
    const Member& x = a.members[i];
    const Member& y = b.members[i];
    if (x.name != y.name) return differ("member name " + x.name + " vs " + y.name);
    if (x.key != y.key) return differ("@key of " + x.name);
    std::string difference = StructuralDifference(*x.type, *y.type, where + "." + x.name);
    if (!difference.empty()) return difference;
  }
  if (a.enumerators.size() != b.enumerators.size()) return differ("enumerator count");
  for (std::size_t i = 0; i < a.enumerators.size(); ++i) {
    if (a.enumerators[i].name != b.enumerators[i].name ||
        a.enumerators[i].value != b.enumerators[i].value) {
      return differ("enumerator " + a.enumerators[i].name);
    }
  }
  return "";
}

// Writes `type`, parses the text back and compares.
void ExpectRoundTrip(const Type& type) {
  const std::string idl = WriteIdl(type);
  IdlParseResult parsed = ParseIdl({{"x.idl", idl}});
  ASSERT_TRUE(parsed.errors.empty()) << parsed.errors.front() << "\n" << idl;
  const Type* back = parsed.registry.Find(type.name);
  ASSERT_NE(back, nullptr) << type.name << " missing from\n" << idl;
  EXPECT_EQ(StructuralDifference(type, *back, type.name), "") << idl;
}

std::size_t Count(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++count;
  }
  return count;
}

TEST(StructuralDifference, FindsADifferenceDeepInTheTree) {
  const TypeRegistry a = ParseValid("module m { struct P { double x; }; struct S { P p[2]; }; };");
  const TypeRegistry b = ParseValid("module m { struct P { float x; }; struct S { P p[2]; }; };");
  EXPECT_EQ(StructuralDifference(*a.Find("m::S"), *a.Find("m::S"), "m::S"), "");
  EXPECT_THAT(StructuralDifference(*a.Find("m::S"), *b.Find("m::S"), "m::S"),
              HasSubstr("m::S.p element.x"));
}

TEST(WriteIdl, EveryLinkedStructAndEnumParsesBackEqual) {
  int checked = 0;
  for (const std::string& name : LinkedTypes().TypeNames()) {
    const Type& type = LinkedType(name);
    if (type.name != name) continue;  // a typedef: it names an anonymous type
    SCOPED_TRACE(name);
    ExpectRoundTrip(type);
    ++checked;
  }
  // The plexus messages and reflect_test.idl: a registry that lost its types would pass above.
  EXPECT_GE(checked, 13);
}

TEST(WriteIdl, ScalarIsWrittenWithItsHeaderInOneModuleBlock) {
  EXPECT_EQ(WriteIdl(LinkedType("plexus::msg::Scalar")),
            "module plexus { module msg {\n"
            "\n"
            "@final\n"
            "struct SampleHeader {\n"
            "  unsigned long long stamp_ns;\n"
            "  unsigned long long seq;\n"
            "};\n"
            "\n"
            "@final\n"
            "struct Scalar {\n"
            "  plexus::msg::SampleHeader header;\n"
            "  double value;\n"
            "};\n"
            "\n"
            "}; };\n");
}

TEST(WriteIdl, EverythingDefinesEachDependencyOnceAndFirst) {
  const std::string idl = WriteIdl(LinkedType("reflect_test::Everything"));
  for (const char* definition : {"struct SampleHeader {", "struct Base {", "struct Point {",
                                 "enum Color {", "struct Everything : reflect_test::Base {"}) {
    EXPECT_EQ(Count(idl, definition), 1u) << definition << " in\n" << idl;
    if (std::string_view(definition) != "struct Everything : reflect_test::Base {") {
      EXPECT_LT(idl.find(definition), idl.find("struct Everything")) << definition;
    }
  }
  // The base's member is declared by the base only, with its annotations.
  EXPECT_EQ(Count(idl, " id;"), 1u) << idl;
  EXPECT_THAT(idl, HasSubstr("@appendable\nstruct Base {\n  @key long id;\n};"));
  EXPECT_THAT(idl, HasSubstr("@final\nstruct Everything"));
  // Typedefs are spelled out; bounds from constants are their values.
  EXPECT_THAT(idl, HasSubstr("  double v[3];\n"));
  EXPECT_THAT(idl, HasSubstr("  sequence<long, 5> ints;\n"));
  EXPECT_THAT(idl, HasSubstr("  sequence<reflect_test::Point, 7> path;\n"));
  EXPECT_THAT(idl, HasSubstr("  sequence<sequence<short> > nested;\n"));
  EXPECT_THAT(idl, HasSubstr("  double grid[2][3];\n"));
  EXPECT_THAT(idl, HasSubstr("  string<8> short_text;\n"));
  EXPECT_THAT(idl, HasSubstr("}; };\n\nmodule reflect_test {\n"));
}

TEST(WriteIdl, ModulesAreClosedAndReopenedAsTheScopesChange) {
  const TypeRegistry registry = ParseValid(R"(
    enum Top { A, B };
    module a { module b { struct Inner { Top t; }; }; };
    module a { module c { @mutable struct Other { a::b::Inner inner; }; }; };
    module a { struct Outer : a::c::Other { @key wstring<3> w; a::c::Other o[2][1]; }; };
  )");
  const Type& outer = *registry.Find("a::Outer");
  const std::string idl = WriteIdl(outer);
  EXPECT_EQ(idl,
            "enum Top {\n"
            "  A,\n"
            "  B\n"
            "};\n"
            "\n"
            "module a { module b {\n"
            "\n"
            "@appendable\n"
            "struct Inner {\n"
            "  Top t;\n"
            "};\n"
            "\n"
            "};\n"
            "\n"
            "module c {\n"
            "\n"
            "@mutable\n"
            "struct Other {\n"
            "  a::b::Inner inner;\n"
            "};\n"
            "\n"
            "};\n"
            "\n"
            "@appendable\n"
            "struct Outer : a::c::Other {\n"
            "  @key wstring<3> w;\n"
            "  a::c::Other o[2][1];\n"
            "};\n"
            "\n"
            "};\n");
  ExpectRoundTrip(outer);
}

TEST(WriteIdl, SequencesOfArraysGetATypedef) {
  const TypeRegistry registry = ParseValid(R"(
    module m {
      typedef double Vec3[3];
      typedef Vec3 Pair[2];
      struct Track {
        sequence<Vec3> points;
        sequence<sequence<Pair, 4> > pairs;
        sequence<int8> bytes[2];
      };
    };
  )");
  const Type& track = *registry.Find("m::Track");
  const std::string idl = WriteIdl(track);
  EXPECT_THAT(idl, HasSubstr("typedef double Track_array1[3];\n"));
  EXPECT_THAT(idl, HasSubstr("  sequence<Track_array1> points;\n"));
  EXPECT_THAT(idl, HasSubstr("typedef double Track_array2[2][3];\n"));
  EXPECT_THAT(idl, HasSubstr("  sequence<sequence<Track_array2, 4> > pairs;\n"));
  EXPECT_THAT(idl, HasSubstr("  sequence<int8> bytes[2];\n"));
  ExpectRoundTrip(track);
}

TEST(WriteIdl, AnEnumAloneIsItsOwnSchema) {
  EXPECT_EQ(WriteIdl(LinkedType("reflect_test::Color")),
            "module reflect_test {\n\nenum Color {\n  RED,\n  GREEN,\n  BLUE\n};\n\n};\n");
}

}  // namespace
}  // namespace plexus::reflect
