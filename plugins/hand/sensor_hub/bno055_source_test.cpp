// File: hand/sensor_hub/bno055_source_test.cpp
#include "hand/sensor_hub/bno055_source.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "plexus/testing/allocation_counter.h"

namespace plexus::hand::hub {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Quaterniond Quaternion(const SensorEntry& entry) {
  return Eigen::Quaterniond(entry.quat[0], entry.quat[1], entry.quat[2], entry.quat[3])
      .normalized();
}

TEST(Bno055Source, TheModeSwitchLeavesTheFirstReadStaleThenRawLsbsFollow) {
  Bno055Source source(0);
  SensorEntry entry;
  source.Read(0.0, entry);
  EXPECT_EQ(entry.status, kStatusStale);  // NDOF's 7 ms
  source.Read(0.01, entry);
  EXPECT_EQ(entry.status & kStatusStale, 0);
  // Offset-compensated gravity at 100 LSB per m/s^2: 981 within the noise (1.2 LSB) and the
  // offset's rounding.
  EXPECT_NEAR(entry.acc[2], 981, 5);
  EXPECT_NEAR(entry.acc[0], 0, 5);
  // The model's field, x east: 20 uT north, 44 down, at 16 LSB/uT.
  EXPECT_NEAR(entry.mag[1], 320, 15);
  EXPECT_NEAR(entry.mag[2], -704, 15);
  EXPECT_EQ(entry.sys_status, 5);  // fusion algorithm running
  // ToSi is the register tables' scaling.
  const SiReading si = ToSi(entry);
  EXPECT_DOUBLE_EQ(si.specific_force[2], entry.acc[2] / 100.0);
  EXPECT_DOUBLE_EQ(si.orientation[0], entry.quat[0] / 16384.0);
}

TEST(Bno055Source, FollowsATurnWithTheChipsFusion) {
  Bno055Source source(3, 0.5);
  SensorEntry entry;
  double worst = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    source.Read(0.01 * k, entry);
    if (k > 200) worst = std::max(worst, Quaternion(entry).angularDistance(source.Truth(0.01 * k)));
  }
  // 0.5 rad/s at 16 LSB/dps: 458 LSB.
  EXPECT_NEAR(entry.gyr[2], 458, 3);
  EXPECT_LT(worst, 2.0 * kDeg);
  EXPECT_GT(worst, 0.0);
}

TEST(Bno055Source, MagnetometerIsNewEveryFifthReadAndCalibStatRisesAtRest) {
  Bno055Source source(1);
  SensorEntry entry;
  std::vector<int> fresh;
  std::uint8_t gyr_level = 0;
  for (int k = 0; k <= 300; ++k) {
    source.Read(0.01 * k, entry);
    if (k <= 20 && (entry.status & kStatusMagNew) != 0) fresh.push_back(k);
    if (k == 100) {
      EXPECT_EQ(SplitCalibStat(entry.calib_stat).gyroscope, 1);
    }
    gyr_level = SplitCalibStat(entry.calib_stat).gyroscope;
  }
  EXPECT_THAT(fresh, ::testing::ElementsAre(1, 6, 11, 16));
  EXPECT_EQ(gyr_level, 3);
}

TEST(Bno055Source, AHubResetRestartsTheChip) {
  Bno055Source source(2);
  SensorEntry entry;
  for (int k = 0; k <= 300; ++k) source.Read(0.01 * k, entry);
  ASSERT_EQ(SplitCalibStat(entry.calib_stat).gyroscope, 3);
  source.Read(0.0, entry);  // the hub's clock from 0 again
  EXPECT_EQ(entry.status, kStatusStale);
  source.Read(0.01, entry);
  EXPECT_EQ(SplitCalibStat(entry.calib_stat).gyroscope, 0);
}

TEST(Bno055Source, DeterministicPerSensorAndReadsWithoutAllocating) {
  Bno055Source a(4), b(4), c(5);
  SensorEntry ea, eb, ec;
  std::uint64_t allocations = 0;
  bool differs = false;
  for (int k = 0; k < 500; ++k) {
    {
      const plexus::testing::AllocationScope scope;
      a.Read(0.01 * k, ea);
      allocations += scope.allocations();
    }
    b.Read(0.01 * k, eb);
    c.Read(0.01 * k, ec);
    EXPECT_EQ(ea, eb);
    differs = differs || ea.acc != ec.acc;
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(differs);
}

// --stimulus of hand_hub_sim: up by rate * move_s at the period's start, back at its middle.
TEST(BendStimulus, MovesUpAndBackAtItsRateAndHoldsBetween) {
  const BendStimulus bend{.period_s = 0.4, .low_rad = 0.6};
  EXPECT_DOUBLE_EQ(bend.Angle(0.0), 0.6);
  EXPECT_DOUBLE_EQ(bend.Rate(0.01), 4.0);
  EXPECT_NEAR(bend.Angle(0.025), 0.7, 1e-12);
  EXPECT_NEAR(bend.Angle(0.1), 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(bend.Rate(0.1), 0.0);
  EXPECT_DOUBLE_EQ(bend.Rate(0.21), -4.0);
  EXPECT_NEAR(bend.Angle(0.225), 0.7, 1e-12);
  EXPECT_NEAR(bend.Angle(0.3), 0.6, 1e-12);
  EXPECT_NEAR(bend.Angle(0.5), 0.8, 1e-12);          // the next period's hold
  EXPECT_DOUBLE_EQ(BendStimulus{}.Angle(1.0), 0.0);  // period 0: none
  EXPECT_DOUBLE_EQ(BendStimulus{}.Rate(0.01), 0.0);
}

// The chip sees the bend as a motion: its gyroscope's y the rate during a move, its gravity
// turned by the angle between; the detector finds each move's first frame, once, with its sign.
TEST(BendStimulus, TheChipMeasuresTheBendAndTheDetectorStampsEachMoveOnce) {
  const BendStimulus bend{.period_s = 0.4, .low_rad = 0.6};
  Bno055Source source(8);
  source.set_stimulus(bend);
  BendStimulusDetector detector(8, bend);
  SensorEntry entry;
  std::vector<std::pair<int, int>> starts;  // frame, direction
  double gyr_y_in_move = 0.0;
  for (int k = 0; k < 100; ++k) {
    entry = {};
    source.Read(0.01 * k, entry);
    ImuFrame frame{.sample_counter = static_cast<std::uint32_t>(k), .count = 1};
    frame.entries[0] = entry;
    frame.entries[0].sensor_id = 8;
    if (const int direction = detector.MoveStart(frame); direction != 0) {
      starts.emplace_back(k, direction);
    }
    if (k == 42) gyr_y_in_move = ToSi(entry).angular_velocity[1];
    if (k == 15) {
      // Held at 0.8 rad: gravity turned about y, x = -g sin 0.8 (offsets and noise aside).
      EXPECT_NEAR(ToSi(entry).specific_force[0], -9.81 * std::sin(0.8), 0.1);
      EXPECT_NEAR(ToSi(entry).specific_force[2], 9.81 * std::cos(0.8), 0.1);
    }
  }
  EXPECT_NEAR(gyr_y_in_move, 4.0, 0.05);
  // Moves start at 0, 0.2, 0.4, ... s: each found in the first frame read at or after its start
  // (the first frame after boot is stale, NDOF's switch, so the first move shows in the second;
  // 0.01 * 60 falls a rounding short of 0.6 s, so that move shows in frame 61).
  ASSERT_EQ(starts.size(), 5u);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    EXPECT_EQ(starts[i].second, i % 2 == 0 ? 1 : -1) << i;
    const int scheduled = 20 * static_cast<int>(i);
    EXPECT_GE(starts[i].first, scheduled) << i;
    EXPECT_LE(starts[i].first, scheduled + 1) << i;
  }
}

}  // namespace
}  // namespace plexus::hand::hub
