// Tests of hand/bno055/bno055_model: register semantics (pages, CONFIG-only registers, mode
// switches with their delays, reset), the data (noise, bias, remap, the 20 Hz magnetometer, the
// AMG gyroscope quirk), calibration evolving with motion, restored offsets, the fusion
// quaternion, self-test, determinism and no allocation per step.
#include "hand/bno055/bno055_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "plexus/testing/allocation_counter.h"

namespace plexus::hand::bno055 {
namespace {

using std::chrono::milliseconds;
using Time = Bno055Model::Time;
constexpr UartStatus kOk = UartStatus::kWriteSuccess;

// A chip booted at 0, its time and truth kept by the test.
struct Chip {
  explicit Chip(const ModelOptions& options = {}) : model(options) {
    model.PowerOn(Time{0});
    Run(kBootTime);
  }
  void Run(Time duration) {
    const Time end = now + duration;
    while (now < end) {
      now += milliseconds(1);
      model.Step(now, truth);
    }
  }
  UartStatus Set(std::uint8_t reg, std::uint8_t value) {
    const std::uint8_t data[1] = {value};
    return model.Write(now, reg, data);
  }
  std::uint8_t Get(std::uint8_t reg) {
    std::array<std::uint8_t, 1> out{};
    EXPECT_EQ(model.Read(now, reg, out), kOk);
    return out[0];
  }
  void Mode(OperatingMode mode) {
    ASSERT_EQ(Set(kOprMode, static_cast<std::uint8_t>(mode)), kOk);
    Run(milliseconds(20));
  }
  Reading Burst() {
    std::array<std::uint8_t, kBurstSize> bytes{};
    EXPECT_EQ(model.Read(now, kBurstFirst, bytes), kOk);
    const auto mode = static_cast<OperatingMode>(Get(kOprMode));
    Set(kPageId, 1);
    const std::uint8_t gyr_config = Get(kGyrConfig0);
    Set(kPageId, 0);
    return DecodeBurst(bytes,
                       ScalesFor(Get(kUnitSel), GyrLsbPerDps(kSwRevQuirky, mode, gyr_config)));
  }
  Bno055Model model;
  Time now{0};
  Truth truth;
};

ModelOptions Quiet() {
  return {.acc_noise_m_s2 = 0,
          .gyr_noise_rad_s = 0,
          .mag_noise_ut = 0,
          .acc_bias_m_s2 = {},
          .gyr_bias_rad_s = {},
          .mag_bias_ut = {}};
}

TEST(Bno055Model, BootsDeafThenIdentifiesItself) {
  Bno055Model model({.unique_id = {1, 2, 3}});
  model.PowerOn(Time{0});
  EXPECT_FALSE(model.Responsive(milliseconds(649)));
  EXPECT_TRUE(model.Responsive(milliseconds(650)));
  Chip chip({.unique_id = {1, 2, 3}});
  std::array<std::uint8_t, 7> ids{};
  ASSERT_EQ(chip.model.Read(chip.now, kChipId, ids), kOk);
  EXPECT_EQ(ids, (std::array<std::uint8_t, 7>{0xA0, 0xFB, 0x32, 0x0F, 0x11, 0x03, 0x15}));
  EXPECT_EQ(chip.Get(kOprMode), 0);
  EXPECT_EQ(chip.Get(kStResult), 0x0F);
  ASSERT_EQ(chip.Set(kPageId, 1), kOk);
  EXPECT_EQ(chip.Get(kPageId), 1);
  std::array<std::uint8_t, kUniqueIdSize> uid{};
  ASSERT_EQ(chip.model.Read(chip.now, kUniqueId, uid), kOk);
  EXPECT_EQ(uid[0], 1);
  EXPECT_EQ(uid[2], 3);
  EXPECT_EQ(chip.Set(kUniqueId, 9), UartStatus::kRegmapWriteDisabled);
}

TEST(Bno055Model, ConfigOnlyRegistersAreRefusedOutsideConfig) {
  Chip chip;
  EXPECT_EQ(chip.Set(kUnitSel, 0x01), kOk);
  EXPECT_EQ(chip.Set(kChipId, 0x00), UartStatus::kRegmapWriteDisabled);
  EXPECT_EQ(chip.Set(0x6B, 0x00), UartStatus::kRegmapInvalidAddress);
  chip.Mode(OperatingMode::kNdof);
  EXPECT_EQ(chip.Set(kUnitSel, 0x00), UartStatus::kRegmapWriteDisabled);
  EXPECT_EQ(chip.Get(kUnitSel), 0x01);
  EXPECT_EQ(chip.Set(kPageId, 1), kOk);  // PAGE_ID and OPR_MODE: any mode
  EXPECT_EQ(chip.Set(kAccConfig, 0x00), UartStatus::kRegmapWriteDisabled);
  std::array<std::uint8_t, 1> out{};
  EXPECT_EQ(chip.model.Read(chip.now, 0x7F, std::span(out.data(), 1)), kOk);
  std::array<std::uint8_t, 2> past_end{};
  EXPECT_EQ(chip.model.Read(chip.now, 0x7F, past_end), UartStatus::kRegmapInvalidAddress);
}

TEST(Bno055Model, ModeSwitchesTakeTheDatasheetsTimes) {
  Chip chip;
  ASSERT_EQ(chip.Set(kOprMode, 0x0C), kOk);
  std::array<std::uint8_t, 1> mode{};
  EXPECT_EQ(chip.model.Read(chip.now + milliseconds(6), kOprMode, mode), UartStatus::kReadFail);
  EXPECT_EQ(chip.model.Read(chip.now + milliseconds(7), kOprMode, mode), kOk);
  EXPECT_EQ(mode[0], 0x0C);
  chip.Run(milliseconds(7));
  ASSERT_EQ(chip.Set(kOprMode, 0x00), kOk);
  EXPECT_EQ(chip.model.Read(chip.now + milliseconds(18), kOprMode, mode), UartStatus::kReadFail);
  EXPECT_EQ(chip.model.Read(chip.now + milliseconds(19), kOprMode, mode), kOk);
  EXPECT_EQ(mode[0], 0x00);
  chip.Run(milliseconds(19));
  EXPECT_EQ(chip.Set(kOprMode, 0x0E), UartStatus::kWriteFail);
  EXPECT_EQ(chip.Get(kSysErr), 4);
}

TEST(Bno055Model, AmgReportsRawDataAndConfigZeros) {
  Chip chip;
  chip.truth.angular_velocity_rad_s = {0.0, 0.0, 1.0};
  chip.Run(milliseconds(100));
  EXPECT_EQ(chip.Burst().specific_force_m_s2[2], 0.0);  // CONFIG: zeros
  chip.Mode(OperatingMode::kAmg);
  double gz = 0, az = 0;
  for (int i = 0; i < 100; ++i) {
    chip.Run(milliseconds(10));
    const Reading r = chip.Burst();
    gz += r.angular_velocity_rad_s[2] / 100;
    az += r.specific_force_m_s2[2] / 100;
    EXPECT_EQ(r.calibration, CalibrationStat{});  // not available outside fusion
    EXPECT_EQ(r.quaternion[0], 0.0);
  }
  // The bias stays in AMG: 1.002 rad/s and 9.80665 + 0.08 m/s^2.
  EXPECT_NEAR(gz, 1.002, 0.001);
  EXPECT_NEAR(az, 9.887, 0.005);
}

TEST(Bno055Model, AmgGyroscopeScaleFollowsTheRangeOnFirmware0311) {
  Chip chip(Quiet());
  chip.truth.angular_velocity_rad_s = {0.0, 0.0, 100.0 * std::numbers::pi / 180.0};
  ASSERT_EQ(chip.Set(kPageId, 1), kOk);
  ASSERT_EQ(chip.Set(kGyrConfig0, 0x3B), kOk);  // 250 dps
  ASSERT_EQ(chip.Set(kPageId, 0), kOk);
  chip.Mode(OperatingMode::kAmg);
  std::array<std::uint8_t, 6> gyr{};
  ASSERT_EQ(chip.model.Read(chip.now, kGyrData, gyr), kOk);
  EXPECT_EQ(ReadInt16(gyr, 4), 13107);  // 100 dps * 131.072 LSB/dps, not 1600
  chip.Mode(OperatingMode::kConfig);
  chip.Mode(OperatingMode::kNdof);  // fusion forces 2000 dps and 16 LSB/dps
  ASSERT_EQ(chip.model.Read(chip.now, kGyrData, gyr), kOk);
  EXPECT_NEAR(ReadInt16(gyr, 4), 1600, 2);
}

TEST(Bno055Model, MagnetometerUpdatesAt20HzInFusion) {
  Chip chip;
  chip.Mode(OperatingMode::kNdof);
  std::set<std::int16_t> values;
  int changes = 0;
  std::int16_t last = 0;
  for (int tick = 0; tick < 100; ++tick) {  // 1 s
    chip.Run(milliseconds(10));
    std::array<std::uint8_t, 2> mx{};
    ASSERT_EQ(chip.model.Read(chip.now, kMagData, mx), kOk);
    if (tick > 0 && ReadInt16(mx, 0) != last) ++changes;
    last = ReadInt16(mx, 0);
  }
  EXPECT_GE(changes, 17);
  EXPECT_LE(changes, 20);
}

TEST(Bno055Model, CalibrationRisesWithRestFacesAndRotation) {
  Chip chip;
  chip.Mode(OperatingMode::kNdof);
  EXPECT_EQ(chip.model.calibration(), CalibrationStat{});
  chip.Run(milliseconds(500));
  EXPECT_NEAR(chip.Burst().angular_velocity_rad_s[1], -0.006, 0.002);  // the bias, not yet learnt
  chip.Run(milliseconds(1600));
  EXPECT_EQ(chip.Burst().calibration.gyroscope, 3);
  double gy = 0;
  for (int i = 0; i < 50; ++i) {
    chip.Run(milliseconds(10));
    gy += chip.Burst().angular_velocity_rad_s[1] / 50;
  }
  EXPECT_NEAR(gy, 0.0, 0.0005);  // offset-compensated
  // Six faces up in turn, at rest: the accelerometer; the field seen from six directions: the
  // magnetometer (and with the gyroscope, the system).
  const double g = kStandardGravity;
  const std::array<std::array<double, 3>, 6> faces = {
      {{0, 0, g}, {0, 0, -g}, {g, 0, 0}, {-g, 0, 0}, {0, g, 0}, {0, -g, 0}}};
  const std::array<std::array<double, 3>, 6> fields = {
      {{30, 20, 10}, {-30, 20, 10}, {30, -20, 10}, {-30, -20, -10}, {30, 20, -10}, {-30, 20, -10}}};
  for (std::size_t i = 0; i < faces.size(); ++i) {
    chip.truth.specific_force_m_s2 = faces[i];
    chip.truth.magnetic_field_ut = fields[i];
    chip.Run(milliseconds(700));
    EXPECT_EQ(chip.Burst().calibration.accelerometer, std::min<int>(3, (i + 1) / 2));
  }
  const Reading calibrated = chip.Burst();
  EXPECT_EQ(calibrated.calibration, (CalibrationStat{3, 3, 3, 3}));
  // The learnt hard iron and accelerometer bias are gone from the data.
  EXPECT_NEAR(calibrated.magnetic_field_ut[0], -30.0, 1.5);
  EXPECT_NEAR(calibrated.specific_force_m_s2[1], -g, 0.05);
  EXPECT_EQ(chip.model.active_offsets().mag[0], 12 * 16);
}

TEST(Bno055Model, RestoredOffsetsCompensateWithoutRaisingTheStatus) {
  Chip chip(Quiet());
  chip.truth.magnetic_field_ut = {10, 20, -40};
  CalibrationOffsets offsets;
  offsets.mag = {160, 0, 0};  // 10 uT
  const auto block = EncodeOffsets(offsets);
  ASSERT_EQ(chip.model.Write(chip.now, kAccOffset, std::span(block.data(), 6)), kOk);
  EXPECT_EQ(chip.model.active_offsets().mag[0], 0);
  // The MSB applies it (MAG_OFFSET_X_MSB at 0x5C).
  ASSERT_EQ(chip.model.Write(chip.now, kMagOffset, std::span(block.data() + 6, 2)), kOk);
  EXPECT_EQ(chip.model.active_offsets().mag[0], 160);
  chip.Mode(OperatingMode::kNdof);
  chip.Run(milliseconds(100));
  const Reading r = chip.Burst();
  EXPECT_NEAR(r.magnetic_field_ut[0], 0.0, 0.1);
  EXPECT_EQ(r.calibration.magnetometer, 0);
}

TEST(Bno055Model, TheHostsConfigurationRestoresTheTrueOffsets) {
  Chip chip;  // the default biases
  ASSERT_EQ(WriteHostConfiguration(chip.model, chip.now, /*restore=*/true), kOk);
  EXPECT_EQ(chip.Get(kUnitSel), kUnitSelDriver);
  // acc (0.05, -0.03, 0.08) m/s^2 at 100 LSB, hard iron (12, -8, 5) uT at 16, gyro (0.004, -0.006,
  // 0.002) rad/s at 16 LSB/dps.
  const CalibrationOffsets& active = chip.model.active_offsets();
  EXPECT_EQ(active.acc, (std::array<std::int16_t, 3>{5, -3, 8}));
  EXPECT_EQ(active.mag, (std::array<std::int16_t, 3>{192, -128, 80}));
  EXPECT_EQ(active.gyr, (std::array<std::int16_t, 3>{4, -6, 2}));
  EXPECT_EQ(active, chip.model.TrueOffsets());
  chip.Mode(OperatingMode::kNdof);
  chip.Run(milliseconds(500));
  const Reading r = chip.Burst();
  EXPECT_NEAR(r.specific_force_m_s2[2], kStandardGravity, 0.05);  // compensated
  // Without `restore` only UNIT_SEL is written.
  Chip bare;
  ASSERT_EQ(WriteHostConfiguration(bare.model, bare.now, /*restore=*/false), kOk);
  EXPECT_EQ(bare.model.active_offsets(), CalibrationOffsets{});
}

TEST(Bno055Model, FusionQuaternionFollowsTheTruth) {
  Chip chip(Quiet());
  // Sensor yawed +90 deg from ENU about up: its x points north, where the field points.
  chip.truth.magnetic_field_ut = {20.0, 0.0, -44.0};
  chip.Mode(OperatingMode::kNdof);
  chip.Run(milliseconds(3000));
  const Reading r = chip.Burst();
  const Eigen::Quaterniond q(r.quaternion[0], r.quaternion[1], r.quaternion[2], r.quaternion[3]);
  const Eigen::Quaterniond truth(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_LT(q.angularDistance(truth), 1.0 * std::numbers::pi / 180.0)
      << q.w() << " " << q.x() << " " << q.y() << " " << q.z();
  EXPECT_NEAR(r.euler_rad[0], std::numbers::pi / 2, 0.02);
  EXPECT_NEAR(r.gravity_m_s2[2], kStandardGravity, 0.01);
  EXPECT_NEAR(r.linear_acceleration_m_s2[2], 0.0, 0.01);
}

TEST(Bno055Model, AxisRemapAppliesToTheData) {
  Chip chip(Quiet());
  chip.truth.angular_velocity_rad_s = {0.1, 0.2, 0.3};
  ASSERT_EQ(chip.Set(kAxisMapConfig, kPlacements[5].config), kOk);
  ASSERT_EQ(chip.Set(kAxisMapSign, kPlacements[5].sign), kOk);
  ASSERT_EQ(chip.Set(kAxisMapConfig, 0x25), kOk);  // Y twice: kept as it was
  EXPECT_EQ(chip.Get(kAxisMapConfig), kPlacements[5].config);
  chip.Mode(OperatingMode::kAmg);
  const Reading r = chip.Burst();
  EXPECT_NEAR(r.specific_force_m_s2[2], -kStandardGravity, 0.01);
  EXPECT_NEAR(r.angular_velocity_rad_s[0], 0.2, 0.002);
  EXPECT_NEAR(r.angular_velocity_rad_s[1], 0.1, 0.002);
}

TEST(Bno055Model, FailedSelfTestIsReported) {
  Chip chip({.self_test = 0x0D});
  EXPECT_EQ(chip.Get(kStResult), 0x0D);
  EXPECT_EQ(chip.Get(kSysStatus), 1);
  EXPECT_EQ(chip.Get(kSysErr), 3);
}

TEST(Bno055Model, ResetRestoresTheDefaultsAndGoesDeaf) {
  Chip chip;
  ASSERT_EQ(chip.Set(kUnitSel, 0x01), kOk);
  chip.Mode(OperatingMode::kNdof);
  ASSERT_EQ(chip.Set(kSysTrigger, kTriggerResetSystem), kOk);
  EXPECT_FALSE(chip.model.Responsive(chip.now));
  chip.Run(kBootTime);
  EXPECT_EQ(chip.Get(kOprMode), 0);
  EXPECT_EQ(chip.Get(kUnitSel), 0x80);
}

TEST(Bno055Model, DeterministicFromTheSeed) {
  const auto run = [](std::uint64_t seed) {
    Chip chip({.seed = seed});
    chip.Mode(OperatingMode::kNdof);
    chip.Run(milliseconds(500));
    std::array<std::uint8_t, kBurstSize> bytes{};
    chip.model.Read(chip.now, kBurstFirst, bytes);
    return bytes;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
  EXPECT_NE(Bno055Model({.seed = 3}).options().unique_id,
            Bno055Model({.seed = 4}).options().unique_id);
}

TEST(Bno055Model, StepsAndReadsWithoutAllocating) {
  Chip chip;
  chip.Mode(OperatingMode::kNdof);
  std::array<std::uint8_t, kBurstSize> bytes{};
  testing::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    chip.now += milliseconds(10);
    chip.truth.angular_velocity_rad_s = {0.3, 0.0, 0.1 * (i % 7)};
    chip.model.Step(chip.now, chip.truth);
    chip.model.Read(chip.now, kBurstFirst, bytes);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace plexus::hand::bno055
