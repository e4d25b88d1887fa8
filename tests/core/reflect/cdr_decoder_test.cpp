#include "reflect/cdr_decoder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "plexus/msg/diagnostics.h"
#include "plexus/msg/signals.h"
#include "reflect_test/reflect_test.h"
#include "reflect_test_util.h"

namespace plexus::reflect {
namespace {

using ::testing::AnyOf;
using testing::Bool;
using testing::Cdr;
using testing::DeserializeAsPubSubType;
using testing::Enum;
using testing::Get;
using ::testing::HasSubstr;
using testing::Int;
using testing::LinkedType;
using testing::List;
using testing::ParseValid;
using testing::Real;
using testing::SerializeAsPubSubType;
using ::testing::StartsWith;
using testing::Struct;
using testing::Text;
using testing::Uint;

using Bytes = std::vector<std::uint8_t>;

plexus::msg::Scalar MakeScalar() {
  plexus::msg::Scalar scalar;
  scalar.header().stamp_ns(1'700'000'000'123'456'789ULL);
  scalar.header().seq(42);
  scalar.value(-0.1);
  return scalar;
}

plexus::msg::ComponentDiagnostics MakeDiagnostics() {
  plexus::msg::ComponentDiagnostics diagnostics;
  diagnostics.header().stamp_ns(123);
  diagnostics.header().seq(9);
  diagnostics.host("robot-1");
  diagnostics.component_name("neck.controller");
  diagnostics.component_type("std::Pid");
  diagnostics.state(plexus::msg::STATE_ACTIVE);
  diagnostics.step_count(1000);
  diagnostics.last_step_ns(2500);
  diagnostics.max_step_ns(9000);
  diagnostics.overruns(3);
  diagnostics.budget_ns(10'000'000);
  diagnostics.over_budget(2);
  diagnostics.held(true);
  diagnostics.held_by("measurement (topic plant_output)");
  return diagnostics;
}

reflect_test::Point MakePoint(float x, float y) {
  reflect_test::Point point;
  point.x(x);
  point.y(y);
  return point;
}

reflect_test::Everything MakeEverything() {
  reflect_test::Everything e;
  e.id(-42);
  e.header().stamp_ns(77);
  e.header().seq(78);
  e.flag(true);
  e.letter('Q');
  e.wide_letter(L'\u00e9');
  e.raw(0xAB);
  e.i8(-8);
  e.u8(200);
  e.i16(-1600);
  e.u16(60000);
  e.i32(-320000);
  e.u32(4000000000u);
  e.i64(-6400000000000LL);
  e.u64(18000000000000000000ULL);
  e.s(-2);
  e.us(3);
  e.l(-4);
  e.ul(5);
  e.ll(-6);
  e.ull(7);
  e.f(0.1f);
  e.d(-2.5e-300);
  e.text("hello, world");
  e.short_text("8 chars!");
  e.wide_text(L"h\u00e9\U0001F600");
  e.doubles({1.5, -0.25, 1e10});
  e.names({"a", "", "ccc"});
  e.nested({{1, -2}, {}, {3}});
  e.v({0.5, 1.5, 2.5});
  e.ints({1, 2, 3, 4, 5});
  e.grid({{{1, 2, 3}, {4, 5, 6}}});
  e.color(reflect_test::GREEN);
  e.colors({reflect_test::BLUE, reflect_test::RED});
  e.points({MakePoint(1, 2), MakePoint(3, 4)});
  e.path({MakePoint(-1, 0.5f), MakePoint(7, 8), MakePoint(9, 10)});
  e.code({'a', 'b', 'c', 'd'});
  e.bits({true, false, true});
  return e;
}

Value PointValue(double x, double y) { return Struct({{"x", Real(x)}, {"y", Real(y)}}); }

// Every field of a decoded Everything against what MakeEverything() set.
void ExpectEverything(const Value& value) {
  const Type& type = LinkedType("reflect_test::Everything");
  EXPECT_EQ(Get<std::int64_t>(type, value, "id"), -42);
  EXPECT_EQ(Get<std::uint64_t>(type, value, "header.stamp_ns"), 77u);
  EXPECT_EQ(Get<std::uint64_t>(type, value, "header.seq"), 78u);
  EXPECT_TRUE(Get<bool>(type, value, "flag"));
  EXPECT_EQ(Get<std::string>(type, value, "letter"), "Q");
  EXPECT_EQ(Get<std::string>(type, value, "wide_letter"), "\u00e9");
  EXPECT_EQ(Get<std::uint64_t>(type, value, "raw"), 0xABu);
  EXPECT_EQ(Get<std::int64_t>(type, value, "i8"), -8);
  EXPECT_EQ(Get<std::uint64_t>(type, value, "u8"), 200u);
  EXPECT_EQ(Get<std::int64_t>(type, value, "i16"), -1600);
  EXPECT_EQ(Get<std::uint64_t>(type, value, "u16"), 60000u);
  EXPECT_EQ(Get<std::int64_t>(type, value, "i32"), -320000);
  EXPECT_EQ(Get<std::uint64_t>(type, value, "u32"), 4000000000u);
  EXPECT_EQ(Get<std::int64_t>(type, value, "i64"), -6400000000000LL);
  EXPECT_EQ(Get<std::uint64_t>(type, value, "u64"), 18000000000000000000ULL);
  EXPECT_EQ(Get<std::int64_t>(type, value, "s"), -2);
  EXPECT_EQ(Get<std::uint64_t>(type, value, "us"), 3u);
  EXPECT_EQ(Get<std::int64_t>(type, value, "l"), -4);
  EXPECT_EQ(Get<std::uint64_t>(type, value, "ul"), 5u);
  EXPECT_EQ(Get<std::int64_t>(type, value, "ll"), -6);
  EXPECT_EQ(Get<std::uint64_t>(type, value, "ull"), 7u);
  EXPECT_EQ(Get<double>(type, value, "f"), static_cast<double>(0.1f));
  EXPECT_EQ(Get<double>(type, value, "d"), -2.5e-300);
  EXPECT_EQ(Get<std::string>(type, value, "text"), "hello, world");
  EXPECT_EQ(Get<std::string>(type, value, "short_text"), "8 chars!");
  EXPECT_EQ(Get<std::string>(type, value, "wide_text"), "h\u00e9\U0001F600");
  EXPECT_EQ(*value.FindField("doubles"), List({Real(1.5), Real(-0.25), Real(1e10)}));
  EXPECT_EQ(*value.FindField("names"), List({Text("a"), Text(""), Text("ccc")}));
  EXPECT_EQ(*value.FindField("nested"), List({List({Int(1), Int(-2)}), List({}), List({Int(3)})}));
  EXPECT_EQ(*value.FindField("v"), List({Real(0.5), Real(1.5), Real(2.5)}));
  EXPECT_EQ(*value.FindField("ints"), List({Int(1), Int(2), Int(3), Int(4), Int(5)}));
  EXPECT_EQ(*value.FindField("grid"),
            List({List({Real(1), Real(2), Real(3)}), List({Real(4), Real(5), Real(6)})}));
  EXPECT_EQ(*value.FindField("color"), Enum(1, "GREEN"));
  EXPECT_EQ(*value.FindField("colors"), List({Enum(2, "BLUE"), Enum(0, "RED")}));
  EXPECT_EQ(*value.FindField("points"), List({PointValue(1, 2), PointValue(3, 4)}));
  EXPECT_EQ(*value.FindField("path"),
            List({PointValue(-1, 0.5), PointValue(7, 8), PointValue(9, 10)}));
  EXPECT_EQ(*value.FindField("code"), List({Text("a"), Text("b"), Text("c"), Text("d")}));
  EXPECT_EQ(*value.FindField("bits"), List({Bool(true), Bool(false), Bool(true)}));
}

TEST(CdrDecoderTest, DecodesScalarFromTheGeneratedSerializer) {
  const Type& type = LinkedType("plexus::msg::Scalar");
  for (Cdr::Endianness endianness : {Cdr::LITTLE_ENDIANNESS, Cdr::BIG_ENDIANNESS}) {
    const Bytes payload = SerializeAsPubSubType(MakeScalar(), endianness);
    ASSERT_EQ(payload.size(), 28u);
    EXPECT_EQ(payload[1], endianness == Cdr::LITTLE_ENDIANNESS ? 1 : 0);
    Result<Value> value = DecodeSample(type, payload);
    ASSERT_TRUE(value.ok()) << value.message();
    EXPECT_EQ(Get<std::uint64_t>(type, *value, "header.stamp_ns"), 1'700'000'000'123'456'789ULL);
    EXPECT_EQ(Get<std::uint64_t>(type, *value, "header.seq"), 42u);
    EXPECT_EQ(Get<double>(type, *value, "value"), -0.1);
  }
}

TEST(CdrDecoderTest, DecodesDiagnosticsWithBoundedStringsAndAnEnum) {
  const Type& type = LinkedType("plexus::msg::ComponentDiagnostics");
  for (Cdr::Endianness endianness : {Cdr::LITTLE_ENDIANNESS, Cdr::BIG_ENDIANNESS}) {
    Result<Value> value = DecodeSample(type, SerializeAsPubSubType(MakeDiagnostics(), endianness));
    ASSERT_TRUE(value.ok()) << value.message();
    EXPECT_EQ(Get<std::uint64_t>(type, *value, "header.stamp_ns"), 123u);
    EXPECT_EQ(Get<std::uint64_t>(type, *value, "header.seq"), 9u);
    EXPECT_EQ(Get<std::string>(type, *value, "host"), "robot-1");
    EXPECT_EQ(Get<std::string>(type, *value, "component_name"), "neck.controller");
    EXPECT_EQ(Get<std::string>(type, *value, "component_type"), "std::Pid");
    EXPECT_EQ(Get<EnumValue>(type, *value, "state"), (EnumValue{2, "STATE_ACTIVE"}));
    EXPECT_EQ(Get<std::uint64_t>(type, *value, "step_count"), 1000u);
    EXPECT_EQ(Get<std::uint64_t>(type, *value, "last_step_ns"), 2500u);
    EXPECT_EQ(Get<std::uint64_t>(type, *value, "max_step_ns"), 9000u);
    EXPECT_EQ(Get<std::uint64_t>(type, *value, "overruns"), 3u);
  }
}

TEST(CdrDecoderTest, DecodesEveryMemberKindAsTheGeneratedCodeWritesIt) {
  const Type& type = LinkedType("reflect_test::Everything");
  for (Cdr::Endianness endianness : {Cdr::LITTLE_ENDIANNESS, Cdr::BIG_ENDIANNESS}) {
    Result<Value> value = DecodeSample(type, SerializeAsPubSubType(MakeEverything(), endianness));
    ASSERT_TRUE(value.ok()) << value.message();
    ExpectEverything(*value);
  }
}

// Without the encapsulation, alignment counts from the first byte of the CDR stream.
TEST(CdrDecoderTest, DecodesCdrWithoutEncapsulation) {
  const Type& type = LinkedType("reflect_test::Everything");
  for (Cdr::Endianness endianness : {Cdr::LITTLE_ENDIANNESS, Cdr::BIG_ENDIANNESS}) {
    const reflect_test::Everything sample = MakeEverything();
    std::vector<char> buffer(reflect_test::Everything::getCdrSerializedSize(sample) + 16, 0);
    eprosima::fastcdr::FastBuffer fast_buffer(buffer.data(), buffer.size());
    Cdr cdr(fast_buffer, endianness);
    sample.serialize(cdr);
    const Bytes bytes(buffer.begin(), buffer.begin() + cdr.getSerializedDataLength());
    Result<Value> value = DecodeCdr(
        type, bytes, endianness == Cdr::BIG_ENDIANNESS ? Endianness::kBig : Endianness::kLittle);
    ASSERT_TRUE(value.ok()) << value.message();
    ExpectEverything(*value);
    // And back: the same bytes.
    Result<Bytes> encoded = EncodeCdr(
        type, *value, endianness == Cdr::BIG_ENDIANNESS ? Endianness::kBig : Endianness::kLittle);
    ASSERT_TRUE(encoded.ok()) << encoded.message();
    EXPECT_EQ(*encoded, bytes);
  }
}

TEST(CdrEncoderTest, WritesTheSameBytesAsTheGeneratedSerializer) {
  const Type& type = LinkedType("reflect_test::Everything");
  for (Cdr::Endianness endianness : {Cdr::LITTLE_ENDIANNESS, Cdr::BIG_ENDIANNESS}) {
    const Bytes generated = SerializeAsPubSubType(MakeEverything(), endianness);
    Result<Value> value = DecodeSample(type, generated);
    ASSERT_TRUE(value.ok()) << value.message();
    Result<Bytes> encoded = EncodeSample(
        type, *value, endianness == Cdr::BIG_ENDIANNESS ? Endianness::kBig : Endianness::kLittle);
    ASSERT_TRUE(encoded.ok()) << encoded.message();
    EXPECT_EQ(*encoded, generated);
  }
}

TEST(CdrEncoderTest, GeneratedCodeReadsWhatTheEncoderWrites) {
  // Built from Values, not decoded: the encoder alone must produce what the generated class reads.
  Value scalar = Struct(
      {{"header", Struct({{"stamp_ns", Uint(5)}, {"seq", Uint(6)}})}, {"value", Real(2.75)}});
  for (Endianness endianness : {Endianness::kLittle, Endianness::kBig}) {
    Result<Bytes> encoded = EncodeSample(LinkedType("plexus::msg::Scalar"), scalar, endianness);
    ASSERT_TRUE(encoded.ok()) << encoded.message();
    EXPECT_EQ((*encoded)[1], endianness == Endianness::kLittle ? 1 : 0);
    plexus::msg::Scalar decoded;
    ASSERT_TRUE(DeserializeAsPubSubType(*encoded, decoded));
    EXPECT_EQ(decoded.header().stamp_ns(), 5u);
    EXPECT_EQ(decoded.header().seq(), 6u);
    EXPECT_EQ(decoded.value(), 2.75);
  }

  // Enumerators by name, integers where the IDL type differs in signedness, fields in any order.
  Value diagnostics = Struct({{"overruns", Int(3)},
                              {"header", Struct({{"seq", Int(9)}, {"stamp_ns", Uint(123)}})},
                              {"host", Text("robot-1")},
                              {"component_name", Text("neck.controller")},
                              {"component_type", Text("std::Pid")},
                              {"state", Text("STATE_ACTIVE")},
                              {"step_count", Uint(1000)},
                              {"last_step_ns", Uint(2500)},
                              {"max_step_ns", Int(9000)},
                              {"budget_ns", Uint(10'000'000)},
                              {"over_budget", Uint(2)},
                              {"held", Bool(true)},
                              {"held_by", Text("measurement (topic plant_output)")},
                              {"fault", Text("")}});
  Result<Bytes> encoded =
      EncodeSample(LinkedType("plexus::msg::ComponentDiagnostics"), diagnostics);
  ASSERT_TRUE(encoded.ok()) << encoded.message();
  plexus::msg::ComponentDiagnostics decoded;
  ASSERT_TRUE(DeserializeAsPubSubType(*encoded, decoded));
  EXPECT_EQ(decoded, MakeDiagnostics());

  Result<Value> everything =
      DecodeSample(LinkedType("reflect_test::Everything"), SerializeAsPubSubType(MakeEverything()));
  ASSERT_TRUE(everything.ok()) << everything.message();
  Result<Bytes> everything_bytes =
      EncodeSample(LinkedType("reflect_test::Everything"), *everything);
  ASSERT_TRUE(everything_bytes.ok()) << everything_bytes.message();
  reflect_test::Everything decoded_everything;
  ASSERT_TRUE(DeserializeAsPubSubType(*everything_bytes, decoded_everything));
  EXPECT_EQ(decoded_everything, MakeEverything());
}

TEST(CdrEncoderTest, DefaultValueIsWhatTheGeneratedConstructorMakes) {
  for (const char* name : {"reflect_test::Everything", "plexus::msg::ComponentDiagnostics"}) {
    const Type& type = LinkedType(name);
    Result<Bytes> encoded = EncodeSample(type, DefaultValue(type));
    ASSERT_TRUE(encoded.ok()) << encoded.message();
    if (std::string(name) == "reflect_test::Everything") {
      EXPECT_EQ(*encoded, SerializeAsPubSubType(reflect_test::Everything()));
    } else {
      EXPECT_EQ(*encoded, SerializeAsPubSubType(plexus::msg::ComponentDiagnostics()));
    }
  }
  const Type& everything = LinkedType("reflect_test::Everything");
  EXPECT_EQ(*DefaultValue(everything).FindField("color"), Enum(0, "RED"));
  EXPECT_EQ(*DefaultValue(everything).FindField("ints"), List({}));
  EXPECT_EQ(*DefaultValue(everything).FindField("v"), List({Real(0), Real(0), Real(0)}));
}

TEST(CdrCodecTest, NestedArraysAndSequencesRoundTrip) {
  const TypeRegistry registry = ParseValid(R"(
    module rt {
      typedef double Pair[2];
      enum Mode { OFF, ON };
      struct Leaf { string<8> name; sequence<Pair> pairs; octet tag; };
      struct Tree {
        int8 small;
        Leaf leaves[2][2];
        sequence<sequence<Leaf, 3>> forest;
        sequence<wstring> words;
        wchar w;
        sequence<Mode> modes;
        sequence<boolean> flags;
        long long last;
      };
    };
  )");
  const Type& tree = *registry.Find("rt::Tree");
  auto leaf = [](std::string name, std::vector<Value> pairs, std::uint64_t tag) {
    return Struct(
        {{"name", Text(std::move(name))}, {"pairs", List(std::move(pairs))}, {"tag", Uint(tag)}});
  };
  const Value value = Struct({
      {"small", Int(-3)},
      {"leaves",
       List({List({leaf("a", {List({Real(1), Real(2)})}, 1), leaf("", {}, 2)}),
             List({leaf("bb", {}, 3),
                   leaf("cccccccc", {List({Real(3), Real(4)}), List({Real(5), Real(6)})}, 255)})})},
      {"forest", List({List({}), List({leaf("x", {}, 9)})})},
      {"words", List({Text("gr\u00fc\u00df"), Text("")})},
      {"w", Text("\u20ac")},
      {"modes", List({Enum(1, "ON"), Enum(0, "OFF")})},
      {"flags", List({Bool(true), Bool(false)})},
      {"last", Int(-9'000'000'000'000'000'000LL)},
  });
  for (Endianness endianness : {Endianness::kLittle, Endianness::kBig}) {
    Result<Bytes> encoded = EncodeSample(tree, value, endianness);
    ASSERT_TRUE(encoded.ok()) << encoded.message();
    Result<Value> decoded = DecodeSample(tree, *encoded);
    ASSERT_TRUE(decoded.ok()) << decoded.message();
    EXPECT_EQ(*decoded, value);
    Result<Bytes> body = EncodeCdr(tree, value, endianness);
    ASSERT_TRUE(body.ok());
    Result<Value> from_body = DecodeCdr(tree, *body, endianness);
    ASSERT_TRUE(from_body.ok()) << from_body.message();
    EXPECT_EQ(*from_body, value);
  }
}

TEST(CdrDecoderTest, AlignmentCountsFromTheEndOfTheEncapsulation) {
  const TypeRegistry registry =
      ParseValid("struct P { octet a; double b; }; struct T { string s; long after; };");
  const Type& type = *registry.Find("P");
  // b is at CDR offset 8, so payload offset 12; not at payload offset 8.
  const Bytes payload = {0, 1, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xf0, 0x3f};
  Result<Value> value = DecodeSample(type, payload);
  ASSERT_TRUE(value.ok()) << value.message();
  EXPECT_EQ(*value, Struct({{"a", Uint(7)}, {"b", Real(1.0)}}));
  // Fast CDR writes "" as length 1 and a NUL but reads length 0 as "" too.
  const Type& text = *registry.Find("T");
  Result<Value> empty = DecodeSample(text, Bytes{0, 1, 0, 0, 0, 0, 0, 0, 5, 0, 0, 0});
  ASSERT_TRUE(empty.ok()) << empty.message();
  EXPECT_EQ(*empty, Struct({{"s", Text("")}, {"after", Int(5)}}));
}

TEST(CdrDecoderTest, MalformedPayloadsNameTheFieldAndOffset) {
  const TypeRegistry registry = ParseValid(R"(
    enum E { A, B };
    struct S1 { string s; };
    struct S4 { string<4> s; };
    struct Q { sequence<long, 2> q; };
    struct D { sequence<double> q; };
    struct F { boolean b; };
    struct En { E e; };
    struct W { wchar c; };
    struct WS { wstring<2> w; };
    struct Arr { double a[1000]; };
    struct In { sequence<string> names; };
    struct Outer { In items[2]; };
  )");
  struct Case {
    const char* type;
    Bytes payload;
    std::string error;
  };
  const std::vector<Case> cases = {
      {"S1", {0, 1}, "payload of 2 bytes is shorter than the 4-byte encapsulation header"},
      {"S1",
       {0, 3, 0, 0},
       "unsupported encapsulation 0x0003 (PL_CDR_LE); only CDR_BE and CDR_LE (XCDR1 plain CDR) "
       "are decoded"},
      {"S1",
       {0, 7, 0, 0},
       "unsupported encapsulation 0x0007 (CDR2_LE); only CDR_BE and CDR_LE (XCDR1 plain CDR) are "
       "decoded"},
      {"S1",
       {0x12, 0x34, 0, 0},
       "unsupported encapsulation 0x1234; only CDR_BE and CDR_LE (XCDR1 plain CDR) are decoded"},
      {"S1", {0, 1, 0, 0, 3, 0}, "payload ends at byte 6 while reading S1.s (4 bytes at offset 4)"},
      {"S1",
       {0, 1, 0, 0, 3, 0, 0, 0, 'a', 'b', 'c'},
       "string S1.s at offset 8 is not NUL-terminated"},
      {"S1",
       {0, 1, 0, 0, 4, 0, 0, 0, 'a', 0, 'b', 0},
       "string S1.s at offset 8 has a NUL before its end"},
      {"S1",
       {0, 1, 0, 0, 100, 0, 0, 0, 'a', 0},
       "payload ends at byte 10 while reading S1.s (100 bytes at offset 8)"},
      {"S4",
       {0, 1, 0, 0, 6, 0, 0, 0, 'a', 'b', 'c', 'd', 'e', 0},
       "string of 5 characters at offset 4 of S4.s exceeds its bound 4"},
      {"Q",
       {0, 1, 0, 0, 3, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0},
       "sequence length 3 at offset 4 of Q.q exceeds its bound 2"},
      {"D",
       {0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 0, 0, 0, 0},
       "sequence of 4294967295 elements at offset 4 of D.q needs at least 8 bytes each, but the "
       "payload has 4 bytes left"},
      // Big-endian; 2 elements fit the 16 bytes left, but not after aligning the first to 8.
      {"D",
       {0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
       "payload ends at byte 24 while reading D.q[1] (8 bytes at offset 20)"},
      {"F", {0, 1, 0, 0, 2}, "invalid boolean 2 at offset 4 of F.b"},
      {"En", {0, 1, 0, 0, 5, 0, 0, 0}, "value 5 at offset 4 of En.e is not an enumerator of E"},
      {"W", {0, 1, 0, 0, 0, 0xd8, 0, 0}, "invalid wide character 0xd800 at offset 4 of W.c"},
      {"WS",
       {0, 1, 0, 0, 3, 0, 0, 0, 'a', 0, 0, 0, 'b', 0, 0, 0, 'c', 0, 0, 0},
       "wstring of 3 characters at offset 4 of WS.w exceeds its bound 2"},
      {"WS",
       {0, 1, 0, 0, 2, 0, 0, 0, 'a', 0, 0, 0},
       "wstring of 2 characters at offset 4 of WS.w needs at least 4 bytes each, but the payload "
       "has 4 bytes left"},
      {"Arr",
       {0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
       "array of 1000 elements at offset 4 of Arr.a needs at least 8 bytes each, but the payload "
       "has 8 bytes left"},
      {"Outer",
       {0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 'x', 'y'},
       "string Outer.items[1].names[0] at offset 16 is not NUL-terminated"},
  };
  for (const Case& c : cases) {
    Result<Value> value = DecodeSample(*registry.Find(c.type), c.payload);
    ASSERT_FALSE(value.ok()) << c.error;
    EXPECT_EQ(value.message(), c.error);
  }
}

TEST(CdrDecoderTest, TruncatedScalarNamesTheMissingField) {
  const Bytes payload = SerializeAsPubSubType(MakeScalar(), Cdr::LITTLE_ENDIANNESS);
  const Type& type = LinkedType("plexus::msg::Scalar");
  Result<Value> value = DecodeSample(type, Bytes(payload.begin(), payload.begin() + 20));
  ASSERT_FALSE(value.ok());
  EXPECT_EQ(value.message(),
            "payload ends at byte 20 while reading plexus::msg::Scalar.value (8 bytes at offset "
            "20)");
  value = DecodeSample(type, Bytes(payload.begin(), payload.begin() + 9));
  ASSERT_FALSE(value.ok());
  EXPECT_EQ(value.message(),
            "payload ends at byte 9 while reading plexus::msg::Scalar.header.stamp_ns (8 bytes at "
            "offset 4)");
}

TEST(CdrDecoderTest, EveryTruncationIsAnError) {
  for (const char* name : {"plexus::msg::ComponentDiagnostics", "reflect_test::Everything"}) {
    const Type& type = LinkedType(name);
    const Bytes payload = std::string(name) == "reflect_test::Everything"
                              ? SerializeAsPubSubType(MakeEverything())
                              : SerializeAsPubSubType(MakeDiagnostics());
    for (std::size_t length = 4; length < payload.size(); ++length) {
      Result<Value> value = DecodeSample(type, Bytes(payload.begin(), payload.begin() + length));
      ASSERT_FALSE(value.ok()) << name << " cut at " << length;
      // A sequence too long for what is left is caught before its elements are read.
      EXPECT_THAT(value.message(),
                  AnyOf(StartsWith("payload ends at byte " + std::to_string(length)),
                        HasSubstr("but the payload has")))
          << name << " cut at " << length;
    }
  }
}

TEST(CdrEncoderTest, ValuesThatDoNotFitTheTypeAreErrors) {
  const TypeRegistry registry = ParseValid(R"(
    enum E { A, B };
    struct S {
      boolean b; octet o; int8 i8; uint16 u16; float f; double d; char c; wchar wc;
      string<4> s; wstring w; E e; double a[3]; sequence<long, 2> q; sequence<double> free;
    };
  )");
  const Type& type = *registry.Find("S");
  const Value valid = Struct({{"b", Bool(true)},
                              {"o", Uint(1)},
                              {"i8", Int(-1)},
                              {"u16", Uint(1)},
                              {"f", Real(1)},
                              {"d", Real(1)},
                              {"c", Text("c")},
                              {"wc", Text("\u00e9")},
                              {"s", Text("abcd")},
                              {"w", Text("w")},
                              {"e", Text("B")},
                              {"a", List({Real(1), Real(2), Real(3)})},
                              {"q", List({Int(1)})},
                              {"free", List({})}});
  ASSERT_TRUE(EncodeSample(type, valid).ok()) << EncodeSample(type, valid).message();

  auto with = [&](const std::string& field, Value replacement) {
    Value changed = valid;
    for (Field& f : std::get<Value::Struct>(changed.data)) {
      if (f.name == field) f.value = std::move(replacement);
    }
    return changed;
  };
  struct Case {
    Value value;
    std::string error;
  };
  const std::vector<Case> cases = {
      {Text("x"), "cannot encode S (S) from a string"},
      {with("b", Int(1)), "cannot encode S.b (boolean) from a signed integer"},
      {with("o", Int(256)), "cannot encode S.o (octet): 256 is out of range"},
      {with("o", Int(-1)), "cannot encode S.o (octet): -1 is out of range"},
      {with("i8", Uint(200)), "cannot encode S.i8 (int8): 200 is out of range"},
      {with("u16", Real(1)), "cannot encode S.u16 (uint16) from a double"},
      {with("f", Real(1e300)), "cannot encode S.f (float): 1e+300 is out of range"},
      {with("d", Text("1")), "cannot encode S.d (double) from a string"},
      {with("c", Text("cc")), "cannot encode S.c (char) from a string of 2 characters"},
      {with("wc", Text("")), "cannot encode S.wc (wchar) from a string of 0 characters"},
      {with("wc", Text("\xff")), "cannot encode S.wc: not UTF-8"},
      {with("s", Text("abcde")), "cannot encode S.s (string<4>): 5 characters exceed the bound"},
      {with("s", Text(std::string("a\0b", 3))), "cannot encode S.s: the string contains a NUL"},
      {with("w", Text("\xc0\x80")), "cannot encode S.w: not UTF-8"},  // overlong NUL
      {with("e", Text("C")), "cannot encode S.e: not an enumerator of E (A, B)"},
      {with("e", Int(2)), "cannot encode S.e: not an enumerator of E (A, B)"},
      {with("e", Enum(1, "A")), "cannot encode S.e: A is not value 1 of E"},
      {with("e", Real(1)), "cannot encode S.e (E) from a double"},
      {with("a", List({Real(1)})), "cannot encode S.a (double[3]) from a list of 1 elements"},
      {with("a", Real(1)), "cannot encode S.a (double[3]) from a double"},
      {with("q", List({Int(1), Int(2), Int(3)})),
       "cannot encode S.q (sequence<int32, 2>): 3 elements exceed the bound 2"},
      {with("q", List({Int(1), Text("2")})), "cannot encode S.q[1] (int32) from a string"},
  };
  for (const Case& c : cases) {
    Result<Bytes> encoded = EncodeSample(type, c.value);
    ASSERT_FALSE(encoded.ok()) << c.error;
    EXPECT_EQ(encoded.message(), c.error);
  }

  Value missing = valid;
  std::get<Value::Struct>(missing.data).erase(std::get<Value::Struct>(missing.data).begin() + 1);
  EXPECT_EQ(EncodeSample(type, missing).message(), "cannot encode S: the value has no field \"o\"");
  Value extra = valid;
  std::get<Value::Struct>(extra.data).push_back({"zz", Int(1)});
  EXPECT_EQ(EncodeSample(type, extra).message(),
            "cannot encode S: S has no member \"zz\"; members: b, o, i8, u16, f, d, c, wc, s, w, "
            "e, a, q, free");
  Value repeated = valid;
  std::get<Value::Struct>(repeated.data).push_back({"b", Bool(false)});
  EXPECT_EQ(EncodeSample(type, repeated).message(), "cannot encode S: the value repeats a field");
}

}  // namespace
}  // namespace plexus::reflect
