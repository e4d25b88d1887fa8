#include "plexus/canopen/od.h"

#include <gtest/gtest.h>

#include "core/canopen/test_dictionary.h"

namespace plexus::canopen {
namespace {

using testing::TestDictionary;

std::vector<std::uint8_t> Bytes(std::initializer_list<std::uint8_t> bytes) { return bytes; }

TEST(ObjectDictionary, ReadsAndWritesByIndexAndSubindex) {
  ObjectDictionary od = TestDictionary();
  SdoData value;
  EXPECT_EQ(od.Read(0x1000, 0, &value), 0u);
  EXPECT_EQ(value.AsUnsigned(), 0x00020192u);
  EXPECT_EQ(od.Read(0x1008, 0, &value), 0u);
  EXPECT_EQ(value.AsText(), "iPOS4808 MX-CAN");
  EXPECT_EQ(od.Write(0x6060, 0, Bytes({0xFB})), 0u);
  EXPECT_EQ(*od.Get(0x6060, 0), -5) << "INTEGER8 is sign-extended";
  EXPECT_EQ(*od.Get(0x607D, 1), -1000);
}

TEST(ObjectDictionary, SdoAccessAbortsWithTheCodesOfCia301) {
  ObjectDictionary od = TestDictionary();
  SdoData value;
  EXPECT_EQ(od.Read(0x2000, 0, &value), sdo_abort::kObjectDoesNotExist);
  EXPECT_EQ(od.Read(0x607D, 2, &value), sdo_abort::kSubindexDoesNotExist);
  EXPECT_EQ(od.Read(0x6040, 0, &value), sdo_abort::kReadOfWriteOnly);
  EXPECT_EQ(od.Write(0x6041, 0, Bytes({0, 0})), sdo_abort::kWriteOfReadOnly);
  EXPECT_EQ(od.Write(0x1000, 0, Bytes({0, 0, 0, 0})), sdo_abort::kWriteOfReadOnly) << "const";
  EXPECT_EQ(od.Write(0x6040, 0, Bytes({6})), sdo_abort::kLengthTooLow);
  EXPECT_EQ(od.Write(0x6040, 0, Bytes({6, 0, 0})), sdo_abort::kLengthTooHigh);
  EXPECT_EQ(od.Write(0x6060, 0, Bytes({11})), sdo_abort::kValueTooHigh);
  EXPECT_EQ(od.Write(0x6060, 0, Bytes({0xFA})), sdo_abort::kValueTooLow);
  EXPECT_EQ(*od.Get(0x6060, 0), 0) << "a refused write changes nothing";
}

TEST(ObjectDictionary, StringsStayWithinTheirCapacity) {
  ObjectDictionary od;
  ASSERT_TRUE(od.Add({.index = 0x2100,
                      .subindex = 0,
                      .name = "label",
                      .type = DataType::kVisibleString,
                      .access = Access::kReadWrite,
                      .text = "ab",
                      .capacity = 4})
                  .ok());
  EXPECT_EQ(od.Write(0x2100, 0, Bytes({'w', 'x', 'y', 'z'})), 0u);
  EXPECT_EQ(od.Write(0x2100, 0, Bytes({'v', 'w', 'x', 'y', 'z'})), sdo_abort::kLengthTooHigh);
  SdoData value;
  EXPECT_EQ(od.Read(0x2100, 0, &value), 0u);
  EXPECT_EQ(value.AsText(), "wxyz");
}

TEST(ObjectDictionary, AddRefusesWhatCannotBeRightNamingTheObject) {
  ObjectDictionary od = TestDictionary();
  EXPECT_EQ(od.Add({.index = 0x6041, .subindex = 0, .name = "again"}).message(),
            "0x6041:00 (again) is already in the object dictionary");
  EXPECT_EQ(od.Add({.index = 0x6065,
                    .subindex = 0,
                    .name = "window",
                    .type = DataType::kUnsigned32,
                    .minimum = 10,
                    .maximum = 5})
                .message(),
            "0x6065:00 (window): minimum 10 exceeds maximum 5");
  EXPECT_EQ(od.Add({.index = 0x6066,
                    .subindex = 0,
                    .name = "timeout",
                    .type = DataType::kUnsigned8,
                    .value = 300})
                .message(),
            "0x6066:00 (timeout): initial value 300 is outside its UNSIGNED8 type or range");
}

TEST(ObjectDictionary, TheDeviceSetsValuesWhateverTheSdoRights) {
  ObjectDictionary od = TestDictionary();
  EXPECT_TRUE(od.Set(0x6041, 0, 0x0637).ok());
  EXPECT_EQ(*od.Get(0x6041, 0), 0x0637);
  EXPECT_EQ(od.Set(0x6041, 0, 0x10000).message(),
            "0x6041:00 (statusword, UNSIGNED16) cannot hold 65536");
  EXPECT_EQ(od.Get(0x6042, 0).message(), "0x6042:00 is not in the object dictionary");
  EXPECT_EQ(od.Set(0x6042, 0, 1).code(), StatusCode::kNotFound);
}

TEST(ObjectDictionary, NumberOfReadsEveryWidthSignExtendingTheSignedTypes) {
  struct Case {
    DataType type;
    std::int64_t value;
  };
  const Case cases[] = {
      {DataType::kBoolean, 1},
      {DataType::kInteger8, -128},
      {DataType::kUnsigned8, 0xFE},
      {DataType::kInteger16, -2},
      {DataType::kUnsigned16, 0xFFFE},
      {DataType::kInteger32, -123456789},
      {DataType::kUnsigned32, 0xFEDCBA98},
      {DataType::kReal32, 0x3FC00000},
      {DataType::kInteger64, -0x0123456789ABCDEF},
      {DataType::kUnsigned64, 0x7EDCBA9876543210},
  };
  ObjectDictionary od;
  std::uint8_t subindex = 0;
  for (const Case& c : cases) {
    ASSERT_TRUE(od.Add({.index = 0x2000, .subindex = subindex, .name = "n", .type = c.type}).ok());
    ASSERT_TRUE(od.Set(0x2000, subindex, c.value).ok()) << DataTypeName(c.type);
    EXPECT_EQ(ObjectDictionary::NumberOf(*od.Find(0x2000, subindex)), c.value)
        << DataTypeName(c.type);
    ++subindex;
  }
  // An SDO write of the bytes reads back as the same number.
  EXPECT_EQ(od.Write(0x2000, 5, Bytes({0x34, 0x12, 0xFF, 0xFF})), 0u);
  EXPECT_EQ(ObjectDictionary::NumberOf(*od.Find(0x2000, 5)), -0xEDCC);
}

}  // namespace
}  // namespace plexus::canopen
