#include "reflect/fields.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cfloat>
#include <charconv>
#include <cstring>
#include <string>
#include <vector>

#include "plexus/msg/signals.h"
#include "reflect/cdr_decoder.h"
#include "reflect_test_util.h"

namespace plexus::reflect {
namespace {

using testing::Bool;
using ::testing::ElementsAre;
using testing::Enum;
using testing::Int;
using testing::LinkedType;
using testing::LinkedTypes;
using testing::List;
using testing::ParseValid;
using testing::Real;
using testing::SerializeAsPubSubType;
using testing::Struct;
using testing::Text;
using testing::Uint;

const TypeRegistry& PoseTypes() {
  static const TypeRegistry registry = ParseValid(R"(
    module f {
      enum Mode { OFF, ON };
      struct Quaternion { double x; double y; double z; double w; };
      struct Point { float x; float y; };
      struct Pose {
        Quaternion q;
        double m[2][2];
        Point corners[2];
        sequence<double> values;
        sequence<Point> path;
        sequence<sequence<long> > ragged;
        sequence<string> names;
        string label;
        Mode mode;
        boolean ok;
        char c;
        sequence<Mode> modes;
      };
    };
  )");
  return registry;
}

const Type& Pose() { return *PoseTypes().Find("f::Pose"); }

Value PointValue(double x, double y) { return Struct({{"x", Real(x)}, {"y", Real(y)}}); }

Value MakePose() {
  return Struct({
      {"q",
       Struct(
           {{"x", Real(0.1)}, {"y", Real(1e-300)}, {"z", Real(123456789.125)}, {"w", Real(-0.0)}})},
      {"m", List({List({Real(1), Real(2)}), List({Real(3), Real(4)})})},
      {"corners", List({PointValue(0.1f, -2), PointValue(3.5, 1e30f)})},
      {"values", List({Real(0.5), Real(1e21), Real(3)})},
      {"path", List({PointValue(1, 2), PointValue(3, 4)})},
      {"ragged", List({List({Int(1), Int(-2)}), List({}), List({Int(3)})})},
      {"names", List({Text("a b"), Text("q\"\\"), Text("")})},
      {"label", Text("a, \"b\"")},
      {"mode", Enum(1, "ON")},
      {"ok", Bool(false)},
      {"c", Text("x")},
      {"modes", List({Enum(0, "OFF"), Enum(1, "ON")})},
  });
}

TEST(FieldColumnsTest, Scalar) {
  EXPECT_THAT(FieldColumns(LinkedType("plexus::msg::Scalar")),
              ElementsAre("header.stamp_ns", "header.seq", "value"));
}

TEST(FieldColumnsTest, StructsAndArraysSpreadOverColumnsTheRestIsOne) {
  EXPECT_THAT(FieldColumns(Pose()),
              ElementsAre("q.x", "q.y", "q.z", "q.w", "m[0][0]", "m[0][1]", "m[1][0]", "m[1][1]",
                          "corners[0].x", "corners[0].y", "corners[1].x", "corners[1].y", "values",
                          "path", "ragged", "names", "label", "mode", "ok", "c", "modes"));
}

TEST(FormatRowTest, ScalarDecodedFromTheGeneratedSerializer) {
  plexus::msg::Scalar scalar;
  scalar.header().stamp_ns(1'700'000'000'123'456'789ULL);
  scalar.header().seq(42);
  scalar.value(-0.1);
  const Type& type = LinkedType("plexus::msg::Scalar");
  Result<Value> value = DecodeSample(type, SerializeAsPubSubType(scalar));
  ASSERT_TRUE(value.ok()) << value.message();
  Result<std::vector<std::string>> row = FormatRow(type, *value);
  ASSERT_TRUE(row.ok()) << row.message();
  EXPECT_THAT(*row, ElementsAre("1700000000123456789", "42", "-0.1"));
}

TEST(FormatRowTest, EveryKindOfCell) {
  Result<std::vector<std::string>> row = FormatRow(Pose(), MakePose());
  ASSERT_TRUE(row.ok()) << row.message();
  EXPECT_THAT(*row, ElementsAre("0.1", "1e-300", "123456789.125", "-0",  // q
                                "1", "2", "3", "4",                      // m
                                "0.1", "-2", "3.5", "1e+30",             // corners (floats)
                                "0.5 1e+21 3",                           // values
                                "{1 2} {3 4}",                           // path
                                "[1 -2] [] [3]",                         // ragged
                                R"("a b" "q\"\\" "")",                   // names
                                "a, \"b\"",                              // label
                                "ON", "false", "x", "OFF ON"));
}

TEST(FormatRowTest, DoublesReadBackToTheSameValue) {
  const TypeRegistry registry = ParseValid("struct D { double d; float f; };");
  const Type& type = *registry.Find("D");
  for (double d : {0.1, 1.0 / 3.0, 5e-324, DBL_MAX, -DBL_MIN, 1e22, 123456789012345678.0}) {
    const float f = static_cast<float>(d == 5e-324 ? 1e-45 : d / 1e300);
    Result<std::vector<std::string>> row =
        FormatRow(type, Struct({{"d", Real(d)}, {"f", Real(f)}}));
    ASSERT_TRUE(row.ok()) << row.message();
    double d_back = 0;
    float f_back = 0;
    std::from_chars((*row)[0].data(), (*row)[0].data() + (*row)[0].size(), d_back);
    std::from_chars((*row)[1].data(), (*row)[1].data() + (*row)[1].size(), f_back);
    EXPECT_EQ(std::memcmp(&d_back, &d, sizeof(d)), 0) << (*row)[0];
    EXPECT_EQ(std::memcmp(&f_back, &f, sizeof(f)), 0) << (*row)[1];
  }
}

TEST(FormatRowTest, RowsMatchColumnsForEveryLinkedType) {
  for (const std::string& name : LinkedTypes().TypeNames()) {
    const Type& type = *LinkedTypes().Find(name);
    if (type.kind != TypeKind::kStruct) continue;
    Result<std::vector<std::string>> row = FormatRow(type, DefaultValue(type));
    ASSERT_TRUE(row.ok()) << name << ": " << row.message();
    EXPECT_EQ(row->size(), FieldColumns(type).size()) << name;
  }
}

TEST(FormatRowTest, ValuesOfTheWrongShapeAreErrors) {
  const Type& scalar = LinkedType("plexus::msg::Scalar");
  EXPECT_EQ(FormatRow(scalar, Struct({{"header", DefaultValue(*scalar.members[0].type)},
                                      {"value", Text("1")}}))
                .message(),
            "plexus::msg::Scalar.value (double) holds a string");
  EXPECT_EQ(
      FormatRow(scalar, Struct({{"header", Struct({{"stamp_ns", Uint(1)}})}, {"value", Real(1)}}))
          .message(),
      "plexus::msg::Scalar.header has no field \"seq\"");
  EXPECT_EQ(FormatRow(scalar, List({})).message(),
            "plexus::msg::Scalar (plexus::msg::Scalar) "
            "holds a list");
  Value pose = MakePose();
  std::get<Value::Struct>(pose.data)[1].value = List({List({Real(1), Real(2)})});
  EXPECT_EQ(FormatRow(Pose(), pose).message(), "f::Pose.m (double[2][2]) holds 1 elements");
  pose = MakePose();
  std::get<Value::Struct>(pose.data)[4].value = List({PointValue(1, 2), Int(3)});
  EXPECT_EQ(FormatRow(Pose(), pose).message(), "f::Pose.path[1] (f::Point) holds a signed integer");
}

TEST(SelectFieldTest, SelectsByPath) {
  const Value pose = MakePose();
  EXPECT_EQ(**SelectField(Pose(), pose, "q.w"), Real(-0.0));
  EXPECT_EQ(**SelectField(Pose(), pose, "values[2]"), Real(3));
  EXPECT_EQ(**SelectField(Pose(), pose, "m[1][0]"), Real(3));
  EXPECT_EQ(**SelectField(Pose(), pose, "m[1]"), List({Real(3), Real(4)}));
  EXPECT_EQ(**SelectField(Pose(), pose, "path[1].y"), Real(4));
  EXPECT_EQ(**SelectField(Pose(), pose, "ragged[0][1]"), Int(-2));
  EXPECT_EQ(**SelectField(Pose(), pose, "mode"), Enum(1, "ON"));

  Result<FieldPath> path = ResolveFieldPath(Pose(), "corners[1].x");
  ASSERT_TRUE(path.ok()) << path.message();
  EXPECT_EQ(path->text, "corners[1].x");
  EXPECT_EQ(path->root, &Pose());
  EXPECT_EQ(path->type->name, "float");
  EXPECT_EQ(ResolveFieldPath(Pose(), "m[0]")->type->name, "double[2]");
  EXPECT_EQ(**SelectField(pose, *path), Real(3.5));

  const Type& scalar = LinkedType("plexus::msg::Scalar");
  const Value sample = DefaultValue(scalar);
  EXPECT_EQ(**SelectField(scalar, sample, "header.stamp_ns"), Uint(0));
  EXPECT_EQ(**SelectField(scalar, sample, "value"), Real(0));
}

TEST(SelectFieldTest, ErrorsNameTheValidChoices) {
  const Type& scalar = LinkedType("plexus::msg::Scalar");
  struct Case {
    const Type* type;
    const char* path;
    std::string error;
  };
  const std::vector<Case> cases = {
      {&scalar, "vlaue", "no field \"vlaue\" in plexus::msg::Scalar; fields: header, value"},
      {&scalar, "header.sqe",
       "no field \"sqe\" in plexus::msg::SampleHeader; fields: stamp_ns, seq"},
      {&scalar, "value.x",
       "cannot select \"x\": plexus::msg::Scalar.value is a double, not a struct"},
      {&scalar, "header[0]",
       "cannot index plexus::msg::Scalar.header: it is a plexus::msg::SampleHeader, not an "
       "array or sequence"},
      {&Pose(), "m[2]", "index 2 is out of range for f::Pose.m (double[2][2])"},
      {&Pose(), "m[0][2]", "index 2 is out of range for f::Pose.m[0] (double[2])"},
      {&Pose(), "", "malformed field path \"\": expected a field name at character 1"},
      {&Pose(), "q..w", "malformed field path \"q..w\": expected a field name at character 3"},
      {&Pose(), "q.", "malformed field path \"q.\": expected a field name at character 3"},
      {&Pose(), "1q", "malformed field path \"1q\": expected a field name at character 1"},
      {&Pose(), "q w", "malformed field path \"q w\": expected '.' or '[' at character 2"},
      {&Pose(), "values[",
       "malformed field path \"values[\": expected an index and ']' at "
       "character 8"},
      {&Pose(), "values[x]",
       "malformed field path \"values[x]\": expected an index and ']' at "
       "character 8"},
      {&Pose(), "values[-1]",
       "malformed field path \"values[-1]\": expected an index and ']' "
       "at character 8"},
      {&Pose(), "values[1",
       "malformed field path \"values[1\": expected an index and ']' at "
       "character 8"},
  };
  for (const Case& c : cases) {
    Result<FieldPath> path = ResolveFieldPath(*c.type, c.path);
    ASSERT_FALSE(path.ok()) << c.path;
    EXPECT_EQ(path.message(), c.error);
  }
}

TEST(SelectFieldTest, SampleLevelErrors) {
  const Value pose = MakePose();
  EXPECT_EQ(SelectField(Pose(), pose, "values[5]").message(),
            "index 5 is out of range for f::Pose.values, which has 3 elements");
  EXPECT_EQ(SelectField(Pose(), pose, "path[2].x").message(),
            "index 2 is out of range for f::Pose.path, which has 2 elements");
  EXPECT_EQ(SelectField(Pose(), Struct({}), "q.w").message(),
            "the value of f::Pose has no field \"q\"");
  EXPECT_EQ(SelectField(Pose(), Struct({{"values", Real(1)}}), "values[0]").message(),
            "the value of f::Pose.values is a double, not a list");
}

}  // namespace
}  // namespace plexus::reflect
