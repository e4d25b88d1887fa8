#include "reflect/value_text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "reflect/cdr_decoder.h"
#include "reflect_test_util.h"

namespace plexus::reflect {
namespace {

using testing::Bool;
using testing::Enum;
using testing::Int;
using testing::LinkedType;
using testing::LinkedTypes;
using testing::List;
using testing::ParseValid;
using testing::Real;
using testing::Struct;
using testing::Text;
using testing::Uint;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Value::operator== with nan equal to nan, since the round trips carry nans.
bool Same(const Value& a, const Value& b) {
  if (a.data.index() != b.data.index()) return false;
  if (const auto* x = std::get_if<double>(&a.data)) {
    const double y = std::get<double>(b.data);
    return (std::isnan(*x) && std::isnan(y)) || (*x == y && std::signbit(*x) == std::signbit(y));
  }
  if (const auto* x = std::get_if<Value::List>(&a.data)) {
    const auto& y = std::get<Value::List>(b.data);
    if (x->size() != y.size()) return false;
    for (std::size_t i = 0; i < x->size(); ++i) {
      if (!Same((*x)[i], y[i])) return false;
    }
    return true;
  }
  if (const auto* x = std::get_if<Value::Struct>(&a.data)) {
    const auto& y = std::get<Value::Struct>(b.data);
    if (x->size() != y.size()) return false;
    for (std::size_t i = 0; i < x->size(); ++i) {
      if ((*x)[i].name != y[i].name || !Same((*x)[i].value, y[i].value)) return false;
    }
    return true;
  }
  return a == b;
}

// The field `name` of a struct value, to set it.
Value& At(Value& value, const std::string& name) {
  for (Field& field : std::get<Value::Struct>(value.data)) {
    if (field.name == name) return field.value;
  }
  ADD_FAILURE() << "no field " << name;
  return value;
}

Value Reals(std::vector<double> numbers) {
  Value::List list;
  for (double number : numbers) list.push_back(Real(number));
  return List(std::move(list));
}

Value Scalar(std::uint64_t stamp, std::uint64_t seq, double value) {
  return Struct({{"header", Struct({{"stamp_ns", Uint(stamp)}, {"seq", Uint(seq)}})},
                 {"value", Real(value)}});
}

const Type& ScalarType() { return LinkedType("plexus::msg::Scalar"); }

const TypeRegistry& CommandTypes() {
  static const TypeRegistry registry = ParseValid(R"(
    module t {
      enum Mode { SLOW, MEDIUM };
      struct Vec { double x; double y; };
      struct Command {
        Mode mode;
        double values[5];
        Vec value;
        sequence<long, 3> ids;
        string<4> name;
        sequence<Vec> path;
        sequence<sequence<float> > rows;
        int8 small;
        uint16 port;
        boolean on;
        char letter;
        wstring<2> wide;
      };
      struct Empty {};
      struct Holder { Empty empty; sequence<double> none; };
    };
  )");
  return registry;
}

const Type& Command() { return *CommandTypes().Find("t::Command"); }

// A reflect_test::Everything with a non-default value in every field, and the hard cases:
// extreme integers, nan and infinities, strings YAML must quote.
Value FullEverything() {
  const Type& type = LinkedType("reflect_test::Everything");
  Value value = DefaultValue(type);
  At(value, "id") = Int(-7);
  At(value, "header") = Struct({{"stamp_ns", Uint(UINT64_MAX)}, {"seq", Uint(0)}});
  At(value, "flag") = Bool(true);
  At(value, "letter") = Text(":");
  At(value, "wide_letter") = Text("\xc3\xa9");  // é
  At(value, "raw") = Uint(255);
  At(value, "i8") = Int(-128);
  At(value, "u8") = Uint(255);
  At(value, "i16") = Int(-32768);
  At(value, "u16") = Uint(65535);
  At(value, "i32") = Int(INT32_MIN);
  At(value, "u32") = Uint(UINT32_MAX);
  At(value, "i64") = Int(INT64_MIN);
  At(value, "u64") = Uint(UINT64_MAX);
  At(value, "s") = Int(-1);
  At(value, "us") = Uint(1);
  At(value, "l") = Int(INT32_MAX);
  At(value, "ul") = Uint(7);
  At(value, "ll") = Int(INT64_MAX);
  At(value, "ull") = Uint(12345678901234567890ULL);
  At(value, "f") = Real(static_cast<double>(0.1f));
  At(value, "d") = Real(-kInf);
  At(value, "text") = Text("say \"hi\": a\\b\nnext line\t# not a comment, {[]} 'q'");
  At(value, "short_text") = Text("true");
  At(value, "wide_text") = Text("gr\xc3\xbc\xc3\x9f");
  At(value, "doubles") = Reals({kNan, kInf, -0.0, 1e21, 5e-324, 0.1, 1.0});
  At(value, "names") = List({Text(""), Text("null"), Text(" padded ")});
  At(value, "nested") = List({List({Int(-1), Int(2)}), List({}), List({Int(3)})});
  At(value, "v") = Reals({1.5, -2.5, 1e-300});
  At(value, "ints") = List({Int(INT32_MIN), Int(0), Int(INT32_MAX)});
  At(value, "grid") = List({Reals({1, 2, 3}), Reals({4, 5, kNan})});
  At(value, "color") = Enum(2, "BLUE");
  At(value, "colors") = List({Enum(1, "GREEN"), Enum(0, "RED")});
  At(value, "points") = List({Struct({{"x", Real(1.5)}, {"y", Real(-2)}}),
                              Struct({{"x", Real(kInf)}, {"y", Real(0.25)}})});
  At(value, "path") = List({Struct({{"x", Real(3)}, {"y", Real(4)}})});
  At(value, "code") = List({Text("a"), Text("-"), Text("\""), Text(std::string(1, '\0'))});
  At(value, "bits") = List({Bool(true), Bool(false), Bool(true)});
  return value;
}

void ExpectParsesBack(const Type& type, const Value& value, const std::string& text) {
  Result<Value> back = ParseValueText(type, text);
  ASSERT_TRUE(back.ok()) << back.message() << "\n" << text;
  EXPECT_TRUE(Same(*back, value)) << text << "\nparsed back as\n" << FormatYaml(type, *back);
  // The parsed value has the exact shape of the type: it encodes.
  EXPECT_TRUE(EncodeSample(type, *back).ok()) << EncodeSample(type, *back).message();
}

void ExpectRoundTrips(const Type& type, const Value& value) {
  ExpectParsesBack(type, value, FormatYaml(type, value));
  ExpectParsesBack(type, value, FormatYaml(type, value, {.flow_lists = true}));
  ExpectParsesBack(type, value, FormatJson(type, value));
}

TEST(FormatYaml, WritesNestedStructsAsIndentedBlocks) {
  EXPECT_EQ(FormatYaml(ScalarType(), Scalar(1000, 3, 0.25)),
            "header:\n  stamp_ns: 1000\n  seq: 3\nvalue: 0.25\n");
}

TEST(FormatYaml, WritesListsInBlockOrFlowStyle) {
  Value value = DefaultValue(Command());
  At(value, "values") = Reals({1, 2.5, -3, 0, 1e21});
  At(value, "path") =
      List({Struct({{"x", Real(1)}, {"y", Real(2)}}), Struct({{"x", Real(3)}, {"y", Real(4)}})});
  At(value, "rows") = List({Reals({1, 2}), Reals({}), Reals({3})});
  At(value, "name") = Text("ab c");
  At(value, "mode") = Enum(1, "MEDIUM");
  const std::string common_tail =
      "small: 0\n"
      "port: 0\n"
      "\"on\": false\n"  // YAML 1.1 would read a plain on as true
      "letter: \"\\0\"\n"
      "wide: \"\"\n";
  EXPECT_EQ(FormatYaml(Command(), value),
            "mode: MEDIUM\n"
            "values:\n"
            "- 1.0\n"
            "- 2.5\n"
            "- -3.0\n"
            "- 0.0\n"
            "- 1.0e+21\n"
            "value:\n"
            "  x: 0.0\n"
            "  y: 0.0\n"
            "ids: []\n"
            "name: ab c\n"
            "path:\n"
            "- x: 1.0\n"
            "  y: 2.0\n"
            "- x: 3.0\n"
            "  y: 4.0\n"
            "rows:\n"
            "- - 1.0\n"
            "  - 2.0\n"
            "- []\n"
            "- - 3.0\n" +
                common_tail);
  EXPECT_EQ(FormatYaml(Command(), value, {.flow_lists = true}),
            "mode: MEDIUM\n"
            "values: [1.0, 2.5, -3.0, 0.0, 1.0e+21]\n"
            "value:\n"
            "  x: 0.0\n"
            "  y: 0.0\n"
            "ids: []\n"
            "name: ab c\n"
            "path:\n"
            "- x: 1.0\n"
            "  y: 2.0\n"
            "- x: 3.0\n"
            "  y: 4.0\n"
            "rows: [[1.0, 2.0], [], [3.0]]\n" +
                common_tail);
  const Type& holder = *CommandTypes().Find("t::Holder");
  EXPECT_EQ(FormatYaml(holder, DefaultValue(holder)), "empty: {}\nnone: []\n");
}

TEST(FormatYaml, WritesNumbersExactlyAndNanAndInfAsYaml) {
  const Type& type = LinkedType("reflect_test::Everything");
  const std::string yaml = FormatYaml(type, FullEverything());
  for (const char* line : {"\n  stamp_ns: 18446744073709551615\n", "\ni64: -9223372036854775808\n",
                           "\nf: 0.1\n", "\nd: -.inf\n", "\n- .nan\n", "\n- .inf\n", "\n- -0.0\n",
                           "\n- 5.0e-324\n", "\ncolor: BLUE\n", "\nflag: true\n"}) {
    EXPECT_THAT(yaml, ::testing::HasSubstr(line)) << yaml;
  }
}

TEST(FormatYaml, QuotesStringsOnlyWhenYamlWouldReadThemOtherwise) {
  const Type& type = *LinkedTypes().Find("plexus::msg::LogEntry");
  auto text_line = [&](const std::string& text) {
    Value value = DefaultValue(type);
    At(value, "text") = Text(text);
    const std::string yaml = FormatYaml(type, value);
    const std::size_t at = yaml.find("\ntext: ");
    return yaml.substr(at + 7, yaml.find('\n', at + 1) - at - 7);
  };
  EXPECT_EQ(text_line("hello world"), "hello world");
  EXPECT_EQ(text_line("/plexus/log-1.2_x"), "/plexus/log-1.2_x");
  EXPECT_EQ(text_line(""), "\"\"");
  EXPECT_EQ(text_line("true"), "\"true\"");
  EXPECT_EQ(text_line("Off"), "\"Off\"");
  EXPECT_EQ(text_line("null"), "\"null\"");
  EXPECT_EQ(text_line("42"), "\"42\"");
  EXPECT_EQ(text_line(".inf"), "\".inf\"");
  EXPECT_EQ(text_line("key: value"), "\"key: value\"");
  EXPECT_EQ(text_line("trailing "), "\"trailing \"");
  EXPECT_EQ(text_line("- item"), "\"- item\"");
  EXPECT_EQ(text_line("say \"hi\"\\"), "\"say \\\"hi\\\"\\\\\"");
  EXPECT_EQ(text_line("a\nb\tc\x01"), "\"a\\nb\\tc\\x01\"");
}

TEST(FormatYaml, TruncatesLongListsAndStrings) {
  Value value = DefaultValue(Command());
  At(value, "values") = Reals({1, 2, 3, 4, 5});
  At(value, "rows") = List({Reals({1, 2, 3})});
  At(value, "name") = Text("abcd");
  const TextOptions truncate{.truncate_length = 2};
  const std::string block = FormatYaml(Command(), value, truncate);
  EXPECT_THAT(block, ::testing::HasSubstr("values:\n- 1.0\n- 2.0\n- '...'\nvalue:"));
  EXPECT_THAT(block, ::testing::HasSubstr("\nname: ab...\n"));
  EXPECT_THAT(block, ::testing::HasSubstr("\nrows:\n- - 1.0\n  - 2.0\n  - '...'\n"));
  const std::string flow = FormatYaml(Command(), value, {.flow_lists = true, .truncate_length = 2});
  EXPECT_THAT(flow, ::testing::HasSubstr("\nvalues: [1.0, 2.0, '...']\n"));
  EXPECT_THAT(flow, ::testing::HasSubstr("\nrows: [[1.0, 2.0, '...']]\n"));
  // At the limit nothing is cut.
  EXPECT_THAT(FormatYaml(Command(), value, {.truncate_length = 4}),
              ::testing::HasSubstr("\nname: abcd\n"));
}

TEST(FormatJson, WritesOneCompactLine) {
  EXPECT_EQ(FormatJson(ScalarType(), Scalar(UINT64_MAX, 3, 0.25)),
            R"({"header":{"stamp_ns":18446744073709551615,"seq":3},"value":0.25})");
  EXPECT_EQ(FormatJson(ScalarType(), Scalar(0, 0, kNan)),
            R"({"header":{"stamp_ns":0,"seq":0},"value":"nan"})");
  EXPECT_EQ(FormatJson(ScalarType(), Scalar(0, 0, -kInf)),
            R"({"header":{"stamp_ns":0,"seq":0},"value":"-inf"})");
  const std::string json = FormatJson(LinkedType("reflect_test::Everything"), FullEverything());
  EXPECT_EQ(json.find('\n'), std::string::npos) << json;
  EXPECT_THAT(json, ::testing::HasSubstr(R"("text":"say \"hi\": a\\b\nnext line\t# not)"));
  EXPECT_THAT(json, ::testing::HasSubstr(R"("code":["a","-","\"","\u0000"])"));
  EXPECT_THAT(json, ::testing::HasSubstr(R"("colors":["GREEN","RED"])"));
  EXPECT_THAT(json, ::testing::HasSubstr(R"("doubles":["nan","inf",-0.0,1.0e+21,)"));
}

TEST(ParseValueText, RoundTripsEveryField) {
  ExpectRoundTrips(LinkedType("reflect_test::Everything"), FullEverything());
}

TEST(ParseValueText, RoundTripsTheDefaultsOfEveryLinkedStruct) {
  for (const std::string& name : LinkedTypes().TypeNames()) {
    const Type& type = LinkedType(name);
    if (type.kind != TypeKind::kStruct) continue;
    SCOPED_TRACE(name);
    ExpectRoundTrips(type, DefaultValue(type));
  }
}

TEST(ParseValueText, RoundTripsPlexusMessages) {
  ExpectRoundTrips(ScalarType(), Scalar(UINT64_MAX, 1, kNan));
  const Type& log = LinkedType("plexus::msg::LogEntry");
  Value entry = DefaultValue(log);
  At(entry, "host") = Text("rig-1");
  At(entry, "severity") = Enum(3, "SEVERITY_ERROR");
  At(entry, "text") = Text("valve: \"closed\"\n  retry: yes");
  ExpectRoundTrips(log, entry);
}

TEST(ParseValueText, SetsOnlyTheFieldsGiven) {
  Result<Value> value = ParseValueText(ScalarType(), "{value: 1.5}");
  ASSERT_TRUE(value.ok()) << value.message();
  EXPECT_EQ(*value, Scalar(0, 0, 1.5));
  value = ParseValueText(ScalarType(), "header:\n  seq: 3\n");
  ASSERT_TRUE(value.ok()) << value.message();
  EXPECT_EQ(*value, Scalar(0, 3, 0));
  value = ParseValueText(ScalarType(), R"({"header": {"stamp_ns": 5}, "value": -2})");
  ASSERT_TRUE(value.ok()) << value.message();
  EXPECT_EQ(*value, Scalar(5, 0, -2));
  for (const char* nothing : {"", "{}", "  \n", "header:", "# a comment\n"}) {
    value = ParseValueText(ScalarType(), nothing);
    ASSERT_TRUE(value.ok()) << nothing << ": " << value.message();
    EXPECT_EQ(*value, DefaultValue(ScalarType())) << nothing;
  }
}

TEST(ParseValueText, ReadsListsEnumsAndSpecialNumbers) {
  Result<Value> value = ParseValueText(Command(), R"(
mode: 1
values: [.nan, -.inf, +.INF, 1e3, 7]
ids: [-1, +2]
path:
- {x: 1}
- y: 2
rows: [[0.1]]
small: "-128"
port: 65535
on: True
letter: x
wide: "ß€"
)");
  ASSERT_TRUE(value.ok()) << value.message();
  EXPECT_EQ(At(*value, "mode"), Enum(1, "MEDIUM"));
  const auto& values = std::get<Value::List>(At(*value, "values").data);
  EXPECT_TRUE(std::isnan(std::get<double>(values[0].data)));
  EXPECT_EQ(values[1], Real(-kInf));
  EXPECT_EQ(values[2], Real(kInf));
  EXPECT_EQ(values[3], Real(1000));
  EXPECT_EQ(values[4], Real(7));
  EXPECT_EQ(At(*value, "ids"), List({Int(-1), Int(2)}));
  EXPECT_EQ(At(*value, "path"), List({Struct({{"x", Real(1)}, {"y", Real(0)}}),
                                      Struct({{"x", Real(0)}, {"y", Real(2)}})}));
  // A float field holds the float nearest to what was given.
  EXPECT_EQ(At(*value, "rows"), List({List({Real(static_cast<double>(0.1f))})}));
  EXPECT_EQ(At(*value, "small"), Int(-128));
  EXPECT_EQ(At(*value, "port"), Uint(65535));
  EXPECT_EQ(At(*value, "on"), Bool(true));
  EXPECT_EQ(At(*value, "letter"), Text("x"));
  EXPECT_EQ(At(*value, "wide"), Text("ß€"));
}

// CDR writes a wstring as its count of characters, so a NUL among them decodes (and encodes);
// the text reader takes it too, or `topic pub` could not send what `topic echo` printed.
TEST(ParseValueText, WideStringsMayHoldNul) {
  Result<Value> value = ParseValueText(Command(), R"({wide: "a\0"})");
  ASSERT_TRUE(value.ok()) << value.message();
  EXPECT_EQ(At(*value, "wide"), Text(std::string("a\0", 2)));
  ExpectRoundTrips(Command(), *value);
}

// FormatYaml writes a float's shortest text, which for the largest floats reads as a double just
// beyond FLT_MAX; the reader takes every number that rounds to a finite float (below FLT_MAX
// plus half its ulp, 3.4028235678e38).
TEST(ParseValueText, FloatFieldsTakeWhatRoundsToAFiniteFloat) {
  Value value = DefaultValue(Command());
  At(value, "rows") = List({List({Real(-FLT_MAX), Real(FLT_MAX)})});
  ExpectRoundTrips(Command(), value);
  Result<Value> parsed = ParseValueText(Command(), "{rows: [[3.40282356e38]]}");
  ASSERT_TRUE(parsed.ok()) << parsed.message();
  EXPECT_EQ(At(*parsed, "rows"), List({List({Real(FLT_MAX)})}));
  parsed = ParseValueText(Command(), "{rows: [[3.40282357e38]]}");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.message(), "rows[0][0]: 3.40282357e38 is out of range for float");
}

std::string ErrorOf(const Type& type, const std::string& text) {
  Result<Value> value = ParseValueText(type, text);
  EXPECT_FALSE(value.ok()) << text;
  return value.ok() ? "" : value.message();
}

TEST(ParseValueText, ErrorsNameTheFieldAndTheChoices) {
  EXPECT_EQ(ErrorOf(ScalarType(), "{vlaue: 1}"),
            "no field \"vlaue\" in plexus::msg::Scalar; fields: header, value");
  EXPECT_EQ(ErrorOf(ScalarType(), "{header: {sq: 1}}"),
            "header: no field \"sq\" in plexus::msg::SampleHeader; fields: stamp_ns, seq");
  EXPECT_EQ(ErrorOf(Command(), "{value: {x: abc}}"), "value.x: \"abc\" is not a number (double)");
  EXPECT_EQ(ErrorOf(Command(), "{values: [1, 2, 3, 4, 5, 6]}"),
            "values: 6 elements given, the array has 5");
  EXPECT_EQ(ErrorOf(Command(), "{values: [1]}"), "values: 1 element given, the array has 5");
  EXPECT_EQ(ErrorOf(Command(), "{ids: [1, 2, 3, 4]}"),
            "ids: 4 elements given, the sequence holds at most 3");
  EXPECT_EQ(ErrorOf(Command(), "{mode: FAST}"),
            "mode: no enumerator \"FAST\"; enumerators: SLOW, MEDIUM");
  EXPECT_EQ(ErrorOf(Command(), "{mode: 2}"),
            "mode: no enumerator \"2\"; enumerators: SLOW, MEDIUM");
  EXPECT_EQ(ErrorOf(Command(), "{small: 128}"),
            "small: 128 is out of range for int8 (-128 to 127)");
  EXPECT_EQ(ErrorOf(Command(), "{port: -1}"), "port: -1 is out of range for uint16 (0 to 65535)");
  EXPECT_EQ(ErrorOf(Command(), "{ids: [99999999999999999999]}"),
            "ids[0]: 99999999999999999999 is out of range for int32 (-2147483648 to 2147483647)");
  EXPECT_EQ(ErrorOf(Command(), "{small: 1.5}"), "small: \"1.5\" is not an integer (int8)");
  EXPECT_EQ(ErrorOf(Command(), "{rows: [[1e39]]}"), "rows[0][0]: 1e39 is out of range for float");
  EXPECT_EQ(ErrorOf(Command(), "{path: [{x: 1}, {x: [2]}]}"),
            "path[1].x: expected a double, found a list");
  EXPECT_EQ(ErrorOf(Command(), "{on: yes}"), "on: \"yes\" is not a boolean (true or false)");
  EXPECT_EQ(ErrorOf(Command(), "{letter: ab}"), "letter: \"ab\" is not one character (char)");
  EXPECT_EQ(ErrorOf(Command(), "{name: abcde}"),
            "name: 5 characters given, the string<4> holds at most 4");
  EXPECT_EQ(ErrorOf(Command(), "{wide: ßßß}"),
            "wide: 3 characters given, the wstring<2> holds at most 2");
  EXPECT_EQ(ErrorOf(Command(), "{name: \"a\\0b\"}"),
            "name: the text has a NUL character, which a CDR string cannot hold");
  EXPECT_EQ(ErrorOf(Command(), "{value: 1}"),
            "value: expected a map of the fields of t::Vec, found \"1\"");
  EXPECT_EQ(ErrorOf(Command(), "{values: 1}"),
            "values: expected a list for double[5], found \"1\"");
  EXPECT_EQ(ErrorOf(Command(), "{small: }"), "small: no value given (null) for int8");
  EXPECT_EQ(ErrorOf(Command(), "{small: 1, small: 2}"), "field \"small\" is given twice");
  EXPECT_EQ(ErrorOf(ScalarType(), "[1, 2]"),
            "expected a map of the fields of plexus::msg::Scalar, found a list");
}

TEST(ParseValueText, IntegersUseTheirWholeRange) {
  const Type& everything = LinkedType("reflect_test::Everything");
  Result<Value> value = ParseValueText(
      everything,
      "{u64: 18446744073709551615, i64: -9223372036854775808, ll: 9223372036854775807}");
  ASSERT_TRUE(value.ok()) << value.message();
  EXPECT_EQ(At(*value, "u64"), Uint(UINT64_MAX));
  EXPECT_EQ(At(*value, "i64"), Int(INT64_MIN));
  EXPECT_EQ(At(*value, "ll"), Int(INT64_MAX));
  EXPECT_EQ(ErrorOf(everything, "{u64: 18446744073709551616}"),
            "u64: 18446744073709551616 is out of range for uint64 (0 to 18446744073709551615)");
  EXPECT_EQ(ErrorOf(everything, "{i64: -9223372036854775809}"),
            "i64: -9223372036854775809 is out of range for int64 (-9223372036854775808 to "
            "9223372036854775807)");
}

// Found by the value_text fuzz target: "-0" was kept as a signed 0 in an unsigned field, which
// then encoded and compared as another value than the 0 it is.
TEST(ParseValueText, MinusZeroIsTheUnsignedZeroOfAnUnsignedField) {
  const Type& everything = LinkedType("reflect_test::Everything");
  Result<Value> value = ParseValueText(everything, "{u64: -0, u16: -0, header: {stamp_ns: -0}}");
  ASSERT_TRUE(value.ok()) << value.message();
  EXPECT_EQ(At(*value, "u64"), Uint(0));
  EXPECT_EQ(At(*value, "u16"), Uint(0));
  EXPECT_EQ(*value, DefaultValue(everything));
}

// A wchar or wstring travels as Unicode code points, so its text must be UTF-8; the encoder
// could not send what the reader took (found by the value_text fuzz target).
TEST(ParseValueText, WideTextMustBeUtf8) {
  EXPECT_EQ(ErrorOf(Command(), "{wide: \"a\xff\"}"),
            "wide: the text is not UTF-8 from byte 1 on, and a wide character is a Unicode "
            "character");
  const Type& everything = LinkedType("reflect_test::Everything");
  EXPECT_EQ(ErrorOf(everything, "{wide_letter: \"\xe0\"}"),
            "wide_letter: the text is not UTF-8 from byte 0 on, and a wide character is a Unicode "
            "character");
  // A narrow string is bytes: any of them but NUL.
  Result<Value> narrow = ParseValueText(everything, "{text: \"a\xff\"}");
  ASSERT_TRUE(narrow.ok()) << narrow.message();
  ExpectRoundTrips(everything, *narrow);
}

TEST(ParseValueText, SyntaxErrorsGiveLineAndColumn) {
  EXPECT_EQ(ErrorOf(ScalarType(), "{value: 1"),
            "YAML syntax error at line 1, column 1: end of map flow not found");
  EXPECT_THAT(ErrorOf(ScalarType(), "header:\n  seq: 1\n value: [1, 2"),
              ::testing::StartsWith("YAML syntax error at line 3, column "));
}

}  // namespace
}  // namespace plexus::reflect
