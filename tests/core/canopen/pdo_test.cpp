#include "plexus/canopen/pdo.h"

#include <gtest/gtest.h>

#include <random>

#include "plexus/testing/allocation_counter.h"

namespace plexus::canopen {
namespace {

TEST(PdoMap, EntriesEncodeAsIndexSubindexBits) {
  EXPECT_EQ((PdoMappingEntry{0x6041, 0, 16}.Encode()), 0x60410010u);
  EXPECT_EQ(PdoMappingEntry::Decode(0x60FF0020), (PdoMappingEntry{0x60FF, 0, 32}));
}

TEST(PdoMap, MoreThan64BitsIsRefusedListingTheEntries) {
  const Result<PdoMap> map = PdoMap::Create({{0x6064, 0, 32}, {0x606C, 0, 32}, {0x6041, 0, 16}});
  ASSERT_FALSE(map.ok());
  EXPECT_EQ(map.message(),
            "PDO map of 80 bits (0x6064:00 32 + 0x606C:00 32 + 0x6041:00 16) exceeds the 64 bits "
            "(8 bytes) of a CAN frame");
  EXPECT_EQ(PdoMap::Create({{0x6041, 0, 0}}).message(),
            "PDO map entry 0x6041:00 has 0 bits; an entry has 1..64");
  EXPECT_TRUE(PdoMap::Create({{0x6064, 0, 32}, {0x606C, 0, 32}}).ok());
}

TEST(PdoMap, PacksLittleEndianFromBitZeroAndUnpacksTheSame) {
  const PdoMap map = *PdoMap::Create({{0x6041, 0, 16}, {0x6061, 0, 8}, {0x2000, 1, 4}});
  const std::array<std::uint64_t, 3> values = {0x0237, 0x08, 0xA};
  can::Frame frame;
  ASSERT_TRUE(map.Pack(values, frame));
  EXPECT_EQ(frame.dlc, 4);
  EXPECT_EQ(frame.data[0], 0x37);
  EXPECT_EQ(frame.data[1], 0x02);
  EXPECT_EQ(frame.data[2], 0x08);
  EXPECT_EQ(frame.data[3], 0x0A);
  std::array<std::uint64_t, 3> back{};
  ASSERT_TRUE(map.Unpack(frame, back));
  EXPECT_EQ(back, values);
  frame.dlc = 3;
  EXPECT_FALSE(map.Unpack(frame, back)) << "shorter than the map";
}

TEST(PdoMap, RandomMapsRoundTripRandomValues) {
  std::mt19937 random(13);
  for (int trial = 0; trial < 1000; ++trial) {
    std::vector<PdoMappingEntry> entries;
    std::size_t bits = 0;
    while (true) {
      const auto width = static_cast<std::uint8_t>(std::uniform_int_distribution<>(1, 32)(random));
      if (bits + width > 64) break;
      entries.push_back({0x2000, static_cast<std::uint8_t>(entries.size()), width});
      bits += width;
    }
    const PdoMap map = *PdoMap::Create(entries);
    std::vector<std::uint64_t> values;
    for (const PdoMappingEntry& entry : entries) {
      values.push_back(random() & ((std::uint64_t{1} << entry.bits) - 1));
    }
    can::Frame frame;
    ASSERT_TRUE(map.Pack(values, frame));
    std::vector<std::uint64_t> back(values.size());
    ASSERT_TRUE(map.Unpack(frame, back));
    ASSERT_EQ(back, values) << trial;
  }
}

TEST(PdoMap, SignExtendGivesNegativePositions) {
  EXPECT_EQ(SignExtend(0xFFFFFFFF, 32), -1);
  EXPECT_EQ(SignExtend(0x7FFFFFFF, 32), 0x7FFFFFFF);
  EXPECT_EQ(SignExtend(0x8, 4), -8);
}

TEST(PdoMap, PackingAndUnpackingDoNotAllocate) {
  const PdoMap map = *PdoMap::Create({{0x6064, 0, 32}, {0x606C, 0, 32}});
  std::array<std::uint64_t, 2> values = {1, 2};
  can::Frame frame;
  plexus::testing::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    map.Pack(values, frame);
    map.Unpack(frame, values);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

PdoConfig Tpdo2() {
  return {.direction = PdoDirection::kTransmit,
          .number = 2,
          .cob_id = DefaultPdoCobId(PdoDirection::kTransmit, 2, 3),
          .transmission_type = transmission_type::kEverySync,
          .inhibit_time_100us = 10,
          .event_timer_ms = 100,
          .map = *PdoMap::Create({{0x6064, 0, 32}, {0x606C, 0, 32}})};
}

TEST(PdoConfiguration, WritesFollowTheSpecificationsOrder) {
  const Result<std::vector<SdoWrite>> writes = PdoConfigurationWrites(Tpdo2());
  ASSERT_TRUE(writes.ok()) << writes.message();
  const std::vector<SdoWrite> expected = {
      {0x1801, 1, 0x80000283, 4},                     // invalidate
      {0x1801, 2, 1, 1},                              // transmission type
      {0x1801, 3, 10, 2},                             // inhibit time
      {0x1801, 5, 100, 2},                            // event timer
      {0x1A01, 0, 0, 1},                              // no entries
      {0x1A01, 1, 0x60640020, 4},                     // the entries
      {0x1A01, 2, 0x606C0020, 4}, {0x1A01, 0, 2, 1},  // their count
      {0x1801, 1, 0x00000283, 4},                     // validate
  };
  EXPECT_EQ(*writes, expected);
}

TEST(PdoConfiguration, ReadBackChecksTheFinalValues) {
  const PdoConfig config = Tpdo2();
  const std::vector<SdoWrite> read_back = *PdoReadBack(config);
  ASSERT_EQ(read_back.size(), 7u);
  EXPECT_EQ(read_back.front(), (SdoWrite{0x1801, 1, 0x283, 4}));
  EXPECT_EQ(read_back[4], (SdoWrite{0x1A01, 0, 2, 1}));
  EXPECT_EQ(read_back.back(), (SdoWrite{0x1A01, 2, 0x606C0020, 4}));
  EXPECT_TRUE(CheckPdoReadBack(3, config, read_back.front(), 0x40000283).ok())
      << "bit 30 is the device's";
  const Status wrong = CheckPdoReadBack(3, config, read_back[5], 0x60410010);
  EXPECT_EQ(wrong.code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(wrong.message(),
            "node 3 TPDO2: read back 0x1A01:01 = 0x60410010, configured 0x60640020");
}

TEST(PdoConfiguration, BadConfigurationsNameThePdo) {
  PdoConfig config = Tpdo2();
  config.transmission_type = 245;
  EXPECT_EQ(CheckPdoConfig(config).message(),
            "TPDO2: transmission type 245 is reserved (valid: 0..240, 252..255)");
  config = Tpdo2();
  config.cob_id = 0x800;
  EXPECT_NE(CheckPdoConfig(config).message().find("does not fit 11 bits"), std::string::npos);
  config = Tpdo2();
  config.direction = PdoDirection::kReceive;
  EXPECT_NE(CheckPdoConfig(config).message().find("RPDO2: an RPDO has no inhibit time"),
            std::string::npos);
  config = Tpdo2();
  config.number = 0;
  EXPECT_FALSE(PdoConfigurationWrites(config).ok());
}

class PdoParameterWrites : public ::testing::Test {
 protected:
  void SetUp() override {
    Add({.index = 0x1801,
         .subindex = 1,
         .name = "COB-ID",
         .type = DataType::kUnsigned32,
         .value = 0x283});
    Add({.index = 0x1801, .subindex = 2, .name = "type", .type = DataType::kUnsigned8});
    Add({.index = 0x1A01,
         .subindex = 0,
         .name = "count",
         .type = DataType::kUnsigned8,
         .value = 1});
    for (std::uint8_t sub = 1; sub <= 8; ++sub) {
      Add({.index = 0x1A01,
           .subindex = sub,
           .name = "entry",
           .type = DataType::kUnsigned32,
           .value = sub == 1 ? 0x60640020 : 0});
    }
    Add({.index = 0x6064,
         .subindex = 0,
         .name = "position",
         .type = DataType::kInteger32,
         .access = Access::kReadOnly,
         .pdo_mappable = true});
    Add({.index = 0x6040,
         .subindex = 0,
         .name = "controlword",
         .type = DataType::kUnsigned16,
         .access = Access::kWriteOnly,
         .pdo_mappable = true});
    Add({.index = 0x1008,
         .subindex = 0,
         .name = "name",
         .type = DataType::kVisibleString,
         .access = Access::kConst});
  }
  void Add(ObjectSpec spec) { ASSERT_TRUE(od_.Add(std::move(spec)).ok()); }
  std::uint32_t Check(std::uint16_t index, std::uint8_t subindex, std::uint32_t value) {
    return CheckPdoParameterWrite(od_, index, subindex, SdoData::Unsigned(value, 4));
  }

  ObjectDictionary od_;
};

TEST_F(PdoParameterWrites, FollowTheRulesOfCia301) {
  EXPECT_EQ(Check(0x1A01, 1, 0x60640020), sdo_abort::kUnsupportedAccess) << "the PDO is valid";
  EXPECT_EQ(Check(0x1801, 1, 0x284), sdo_abort::kInvalidValue) << "a valid PDO's id changed";
  EXPECT_EQ(Check(0x1801, 1, 0x80000283), 0u) << "invalidating is fine";
  ASSERT_TRUE(od_.Set(0x1801, 1, 0x80000283).ok());
  EXPECT_EQ(Check(0x1A01, 1, 0x60640020), sdo_abort::kUnsupportedAccess) << "count is not 0";
  ASSERT_TRUE(od_.Set(0x1A01, 0, 0).ok());
  EXPECT_EQ(Check(0x1A01, 1, 0x60640020), 0u);
  EXPECT_EQ(Check(0x1A01, 1, 0x60650020), sdo_abort::kObjectDoesNotExist);
  EXPECT_EQ(Check(0x1A01, 1, 0x60400010), sdo_abort::kCannotBeMapped) << "wo in a TPDO";
  EXPECT_EQ(Check(0x1A01, 1, 0x10080008), sdo_abort::kCannotBeMapped) << "not mappable";
  EXPECT_EQ(Check(0x1A01, 1, 0x60640010), sdo_abort::kCannotBeMapped) << "wrong length";
  for (std::uint8_t sub = 1; sub <= 3; ++sub) ASSERT_TRUE(od_.Set(0x1A01, sub, 0x60640020).ok());
  EXPECT_EQ(Check(0x1A01, 0, 2), 0u);
  EXPECT_EQ(Check(0x1A01, 0, 3), sdo_abort::kPdoLengthExceeded) << "96 bits";
  EXPECT_EQ(Check(0x1A01, 0, 65), sdo_abort::kPdoLengthExceeded);
  EXPECT_EQ(Check(0x1801, 2, 241), sdo_abort::kInvalidValue);
  EXPECT_EQ(Check(0x6064, 0, 5), 0u) << "not a PDO parameter";
}

// Found by the fuzz target ipos_sim (tests/fuzz/regressions/ipos_sim): the
// simulated drive took 0x1800:01 = 0x00000FFF and sent TPDOs on an 11-bit id above 0x7FF.
TEST_F(PdoParameterWrites, AnElevenBitIdentifierAbove7FFIsRefused) {
  EXPECT_EQ(Check(0x1801, 1, 0x80000FFF), sdo_abort::kInvalidValue) << "bits 11-28 set";
  EXPECT_EQ(Check(0x1801, 1, 0x80000800), sdo_abort::kInvalidValue);
  EXPECT_EQ(Check(0x1801, 1, 0x800007FF), 0u) << "the largest 11-bit identifier";
  EXPECT_EQ(Check(0x1801, 1, 0xA0000FFF), 0u) << "29-bit, with bit 29";
}

}  // namespace
}  // namespace plexus::canopen
