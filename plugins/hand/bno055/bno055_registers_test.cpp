// Tests of hand/bno055/bno055_registers: names, bit fields, the remap placements, the offset
// block's layout, the scales (with firmware 0x0311's AMG gyroscope) and the burst's decoding.
#include "hand/bno055/bno055_registers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace plexus::hand::bno055 {
namespace {

TEST(Bno055Registers, ModesHaveNamesAndKinds) {
  EXPECT_EQ(ModeName(0x0C), "NDOF");
  EXPECT_EQ(ModeName(0x07), "AMG");
  EXPECT_EQ(ModeName(0x0D), "0x0D (not a mode)");
  EXPECT_FALSE(ModeFromRegister(0x0F).has_value());
  EXPECT_TRUE(IsFusion(OperatingMode::kImu));
  EXPECT_FALSE(IsFusion(OperatingMode::kAmg));
  EXPECT_FALSE(SensorsOf(OperatingMode::kImu).mag);
  EXPECT_TRUE(SensorsOf(OperatingMode::kNdof).mag);
}

TEST(Bno055Registers, StatusAndErrorNames) {
  EXPECT_EQ(SystemStatusName(5), "fusion running");
  EXPECT_EQ(SystemStatusName(7), "unknown status 0x07");
  EXPECT_EQ(SystemErrorName(3), "self-test failed");
  EXPECT_EQ(SystemErrorName(0x0B), "unknown error 0x0B");
  EXPECT_EQ(FailedSelfTests(0x0F), "");
  EXPECT_EQ(FailedSelfTests(0x0D), "magnetometer");
  EXPECT_EQ(FailedSelfTests(0x06), "accelerometer, MCU");
}

TEST(Bno055Registers, CalibStatFields) {
  EXPECT_EQ(DecodeCalibStat(0b11'10'01'00),
            (CalibrationStat{.system = 3, .gyroscope = 2, .accelerometer = 1, .magnetometer = 0}));
  for (int value = 0; value < 256; ++value) {
    EXPECT_EQ(EncodeCalibStat(DecodeCalibStat(static_cast<std::uint8_t>(value))), value);
  }
}

TEST(Bno055Registers, AxisMapConfigUsesEachAxisOnce) {
  EXPECT_TRUE(IsValidAxisMapConfig(0x24));
  EXPECT_TRUE(IsValidAxisMapConfig(0x21));
  EXPECT_FALSE(IsValidAxisMapConfig(0x25));  // X and Y both from chip Y
  EXPECT_FALSE(IsValidAxisMapConfig(0x27));  // X from "11"
  EXPECT_FALSE(IsValidAxisMapConfig(0x64));  // bits 7:6 set
}

TEST(Bno055Registers, EveryPlacementIsAProperRotation) {
  for (const AxisRemap& placement : kPlacements) {
    ASSERT_TRUE(IsValidAxisMapConfig(placement.config));
    const auto x = ApplyRemap(placement, {1, 0, 0});
    const auto y = ApplyRemap(placement, {0, 1, 0});
    const auto z = ApplyRemap(placement, {0, 0, 1});
    const double det = x[0] * (y[1] * z[2] - y[2] * z[1]) - y[0] * (x[1] * z[2] - x[2] * z[1]) +
                       z[0] * (x[1] * y[2] - x[2] * y[1]);
    EXPECT_EQ(det, 1.0) << int(placement.config) << " " << int(placement.sign);
  }
  EXPECT_EQ(ApplyRemap(kPlacements[1], {1, 2, 3}), (std::array<double, 3>{1, 2, 3}));
  // P0: X = -chip Y, Y = chip X.
  EXPECT_EQ(ApplyRemap(kPlacements[0], {1, 2, 3}), (std::array<double, 3>{-2, 1, 3}));
  // P5: X and Y swapped, Z negated.
  EXPECT_EQ(ApplyRemap(kPlacements[5], {1, 2, 3}), (std::array<double, 3>{2, 1, -3}));
}

TEST(Bno055Registers, OffsetBlockLayout) {
  const CalibrationOffsets offsets{.acc = {1, -2, 3},
                                   .mag = {-400, 500, 600},
                                   .gyr = {7, 8, -9},
                                   .acc_radius = 1000,
                                   .mag_radius = -960};
  const auto block = EncodeOffsets(offsets);
  EXPECT_EQ(block[0], 1);                           // ACC_OFFSET_X_LSB, 0x55
  EXPECT_EQ(block[kMagOffset - kAccOffset], 0x70);  // -400 = 0xFE70
  EXPECT_EQ(block[kMagOffset - kAccOffset + 1], 0xFE);
  EXPECT_EQ(block[kGyrOffset - kAccOffset], 7);
  EXPECT_EQ(block[21], 0xFC);  // MAG_RADIUS_MSB, 0x6A: -960 = 0xFC40
  EXPECT_EQ(DecodeOffsets(block), offsets);
  EXPECT_EQ(kAccOffset + kOffsetBlockSize, kMagRadius + 2u);
}

TEST(Bno055Registers, GyroscopeScaleFollowsTheRangeOnlyInAmgOnFirmware0311) {
  EXPECT_EQ(GyrLsbPerDps(kSwRevQuirky, OperatingMode::kNdof, 0x03), 16.0);
  EXPECT_DOUBLE_EQ(GyrLsbPerDps(kSwRevQuirky, OperatingMode::kAmg, 0x38), 16.384);
  EXPECT_DOUBLE_EQ(GyrLsbPerDps(kSwRevQuirky, OperatingMode::kAmg, 0x3B), 131.072);  // 250 dps
  EXPECT_EQ(GyrLsbPerDps(0x0308, OperatingMode::kAmg, 0x3B), 16.0);
}

TEST(Bno055Registers, UnitSelChoosesTheScales) {
  const Scales si = ScalesFor(0x00, kGyrLsbPerDps);
  EXPECT_EQ(si.acc_lsb_per_m_s2, 100.0);
  EXPECT_NEAR(si.gyr_lsb_per_rad_s, 16.0 * 180.0 / std::numbers::pi, 1e-9);
  const Scales other = ScalesFor(kUnitAccMg | kUnitGyrRps | kUnitEulRad, kGyrLsbPerDps);
  EXPECT_NEAR(other.acc_lsb_per_m_s2, 1000.0 / kStandardGravity, 1e-12);
  EXPECT_EQ(other.gyr_lsb_per_rad_s, 900.0);
  EXPECT_EQ(other.eul_lsb_per_rad, 900.0);
}

TEST(Bno055Registers, BurstDecodesToSiUnits) {
  std::array<std::uint8_t, kBurstSize> burst{};
  const auto put = [&](std::uint8_t reg, std::int16_t value) {
    WriteInt16(burst, reg - kBurstFirst, value);
  };
  put(kAccData + 4, 981);
  put(kMagData, -640);
  put(kGyrData + 4, 16 * 90);
  put(kEulData, 16 * 180);
  put(kQuaData, 16384);
  put(kQuaData + 6, -8192);
  put(kGrvData + 4, 980);
  burst[kTemp - kBurstFirst] = static_cast<std::uint8_t>(-5);
  burst[kCalibStat - kBurstFirst] = 0xFF;
  const Reading r = DecodeBurst(burst, ScalesFor(kUnitSelDriver, kGyrLsbPerDps));
  EXPECT_DOUBLE_EQ(r.specific_force_m_s2[2], 9.81);
  EXPECT_DOUBLE_EQ(r.magnetic_field_ut[0], -40.0);
  EXPECT_NEAR(r.angular_velocity_rad_s[2], std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(r.euler_rad[0], std::numbers::pi, 1e-12);
  EXPECT_EQ(r.quaternion, (std::array<double, 4>{1.0, 0.0, 0.0, -0.5}));
  EXPECT_DOUBLE_EQ(r.gravity_m_s2[2], 9.8);
  EXPECT_EQ(r.temperature_c, -5.0);
  EXPECT_EQ(r.calibration, (CalibrationStat{3, 3, 3, 3}));
  EXPECT_EQ(kBurstSize, 46u);
}

TEST(Bno055Registers, QuantizeRoundsAndSaturates) {
  EXPECT_EQ(Quantize(1.5), 2);
  EXPECT_EQ(Quantize(-1.5), -2);
  EXPECT_EQ(Quantize(1e9), 32767);
  EXPECT_EQ(Quantize(-1e9), -32768);
  EXPECT_EQ(Quantize(std::nan("")), 0);
}

}  // namespace
}  // namespace plexus::hand::bno055
