#include "monitor/type_catalog.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

namespace plexus::monitor {
namespace {

using ::testing::HasSubstr;

TEST(TypeCatalog, KnowsThePlexusTypesAndThoseOfIdlFiles) {
  {
    std::ofstream file("robot.idl");
    file << "#include \"common.idl\"\nmodule robot {\n@final struct Pose {\n"
            "  plexus::msg::SampleHeader header;\n  double x;\n};\n};\n";
  }
  auto catalog = TypeCatalog::Load({"robot.idl"});
  ASSERT_TRUE(catalog.ok()) << catalog.message();
  ASSERT_NE(catalog->Find("plexus::msg::Scalar"), nullptr);
  const reflect::Type* pose = catalog->Find("::robot::Pose");
  ASSERT_NE(pose, nullptr);
  EXPECT_EQ(pose->members.size(), 2u);
  // Only structs are types of topics.
  EXPECT_EQ(catalog->Find("plexus::msg::LogSeverity"), nullptr);
  EXPECT_EQ(catalog->Find("robot::Twist"), nullptr);
}

TEST(TypeCatalog, ABrokenIdlFileIsRefusedWithItsPlace) {
  {
    std::ofstream file("broken.idl");
    file << "module robot {\nstruct Pose {\n  duble x;\n};\n};\n";
  }
  auto catalog = TypeCatalog::Load({"broken.idl"});
  ASSERT_FALSE(catalog.ok());
  EXPECT_THAT(catalog.message(), HasSubstr("broken.idl:3:"));
  EXPECT_EQ(TypeCatalog::Load({"missing.idl"}).message(),
            "cannot read IDL file missing.idl: No such file or directory");
  // --idl /dev/zero used to read until memory ran out.
  EXPECT_EQ(TypeCatalog::Load({"/dev/zero"}).message(),
            "cannot read IDL file /dev/zero: it is a character device, not a file");
}

}  // namespace
}  // namespace plexus::monitor
