#include "reflect/type.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace plexus::reflect {
namespace {

TEST(PrimitiveTest, SizesAreTheCdrSizes) {
  EXPECT_EQ(PrimitiveSize(Primitive::kBool), 1u);
  EXPECT_EQ(PrimitiveSize(Primitive::kChar), 1u);
  EXPECT_EQ(PrimitiveSize(Primitive::kWChar), 4u);  // as Fast CDR writes wchar_t
  EXPECT_EQ(PrimitiveSize(Primitive::kOctet), 1u);
  EXPECT_EQ(PrimitiveSize(Primitive::kInt16), 2u);
  EXPECT_EQ(PrimitiveSize(Primitive::kUInt32), 4u);
  EXPECT_EQ(PrimitiveSize(Primitive::kInt64), 8u);
  EXPECT_EQ(PrimitiveSize(Primitive::kFloat), 4u);
  EXPECT_EQ(PrimitiveSize(Primitive::kDouble), 8u);
}

TEST(PrimitiveTest, IntegerRanges) {
  EXPECT_TRUE(IsInteger(Primitive::kOctet));
  EXPECT_FALSE(IsInteger(Primitive::kChar));
  EXPECT_FALSE(IsInteger(Primitive::kDouble));
  EXPECT_TRUE(IsSigned(Primitive::kInt8));
  EXPECT_FALSE(IsSigned(Primitive::kUInt64));

  EXPECT_TRUE(IntegerFits(Primitive::kInt8, std::int64_t{-128}));
  EXPECT_FALSE(IntegerFits(Primitive::kInt8, std::int64_t{128}));
  EXPECT_FALSE(IntegerFits(Primitive::kUInt16, std::int64_t{-1}));
  EXPECT_TRUE(IntegerFits(Primitive::kUInt32, std::uint64_t{4294967295u}));
  EXPECT_FALSE(IntegerFits(Primitive::kUInt32, std::uint64_t{4294967296u}));
  EXPECT_TRUE(IntegerFits(Primitive::kUInt64, std::numeric_limits<std::uint64_t>::max()));
  EXPECT_FALSE(IntegerFits(Primitive::kInt64, std::numeric_limits<std::uint64_t>::max()));
  EXPECT_TRUE(IntegerFits(Primitive::kInt64, std::numeric_limits<std::int64_t>::min()));
}

TEST(TypeTest, AnonymousTypesAreSpelledAsInIdl) {
  const Type double_type = PrimitiveType(Primitive::kDouble);
  EXPECT_EQ(double_type.name, "double");
  EXPECT_EQ(StringType(0, false).name, "string");
  EXPECT_EQ(StringType(64, false).name, "string<64>");
  EXPECT_EQ(StringType(5, true).name, "wstring<5>");
  EXPECT_EQ(SequenceType(double_type, 0).name, "sequence<double>");
  EXPECT_EQ(SequenceType(double_type, 5).name, "sequence<double, 5>");

  // double m[2][3]: an array of 2 arrays of 3, spelled with the outer dimension first.
  const Type row = ArrayType(double_type, 3);
  const Type matrix = ArrayType(row, 2);
  EXPECT_EQ(row.name, "double[3]");
  EXPECT_EQ(matrix.name, "double[2][3]");
  EXPECT_EQ(matrix.length, 2u);
  EXPECT_EQ(matrix.element, &row);
  const Type sequence = SequenceType(row, 0);
  EXPECT_EQ(ArrayType(sequence, 4).name, "sequence<double[3]>[4]");
}

TEST(TypeRegistryTest, FindsNamedTypesAliasesAndConstants) {
  TypeRegistry registry;
  const Type* double_type = registry.Intern(PrimitiveType(Primitive::kDouble));
  Type point;
  point.kind = TypeKind::kStruct;
  point.name = "geo::Point";
  point.members = {{"x", double_type, false}, {"y", double_type, true}};
  const Type* added = registry.Add(point);
  ASSERT_NE(added, nullptr);
  EXPECT_EQ(registry.Add(point), nullptr) << "the name is taken";
  EXPECT_TRUE(registry.AddAlias("geo::Position", added));
  EXPECT_FALSE(registry.AddAlias("geo::Point", double_type));
  EXPECT_TRUE(registry.AddConstant("geo::kDim", std::int64_t{2}));
  EXPECT_FALSE(registry.AddConstant("geo::kDim", std::int64_t{3}));

  EXPECT_EQ(registry.Find("geo::Point"), added);
  EXPECT_EQ(registry.Find("::geo::Point"), added);
  EXPECT_EQ(registry.Find("geo::Position"), added);
  EXPECT_EQ(registry.Find("Point"), nullptr) << "names are fully scoped";
  ASSERT_NE(registry.FindConstant("::geo::kDim"), nullptr);
  EXPECT_EQ(std::get<std::int64_t>(*registry.FindConstant("geo::kDim")), 2);
  EXPECT_EQ(registry.FindConstant("geo::Point"), nullptr);
  EXPECT_EQ(registry.TypeNames(), (std::vector<std::string>{"geo::Point", "geo::Position"}));
  EXPECT_EQ(MemberNames(*added), "x, y");
}

TEST(TypeRegistryTest, InternSharesOneNodePerAnonymousType) {
  TypeRegistry registry;
  const Type* a = registry.Intern(PrimitiveType(Primitive::kInt32));
  const Type* b = registry.Intern(PrimitiveType(Primitive::kInt32));
  EXPECT_EQ(a, b);
  EXPECT_EQ(registry.Intern(SequenceType(*a, 5)), registry.Intern(SequenceType(*b, 5)));
  EXPECT_NE(registry.Intern(SequenceType(*a, 5)), registry.Intern(SequenceType(*a, 0)));
}

TEST(TypeRegistryTest, MovingKeepsTypesInPlace) {
  TypeRegistry registry;
  const Type* int_type = registry.Intern(PrimitiveType(Primitive::kInt32));
  Type wrapper;
  wrapper.kind = TypeKind::kStruct;
  wrapper.name = "W";
  wrapper.members = {{"i", int_type, false}};
  const Type* added = registry.Add(wrapper);
  TypeRegistry moved = std::move(registry);
  EXPECT_EQ(moved.Find("W"), added);
  EXPECT_EQ(moved.Find("W")->members[0].type, int_type);
}

TEST(TypeTest, EnumeratorNames) {
  Type color;
  color.kind = TypeKind::kEnum;
  color.enumerators = {{"RED", 0}, {"GREEN", 1}};
  EXPECT_EQ(EnumeratorNames(color), "RED, GREEN");
}

}  // namespace
}  // namespace plexus::reflect
