// DriveUnits: increments and iPOS / CiA 402 velocity and acceleration units to output-shaft
// degrees (units.h), as both the drive component and the simulated iPOS use them.
#include "canopen/units/units.h"

#include <gtest/gtest.h>

#include <cmath>

namespace plexus::canopen {
namespace {

TEST(DriveUnits, OneOutputRevolutionIsLinesTimesFourTimesTheGearRatio) {
  const DriveUnits units({.encoder_lines = 500, .gear_ratio = 3.7, .slow_loop_s = 0.001});
  EXPECT_NEAR(units.Degrees(7400), 360.0, 1e-9);
  EXPECT_NEAR(units.Degrees(-1850), -90.0, 1e-9);
  EXPECT_EQ(units.PositionToDrive(360.0), 7400);
  EXPECT_EQ(units.PositionToDrive(-90.0), -1850);
}

TEST(DriveUnits, IposVelocityIsIncrementsPerSlowLoopSampleInSixteenDotSixteen) {
  // 10 rpm at the output = 60 deg/s; 2000 increments/rev * 3.7 = 7400 per output rev, so
  // 60 deg/s = 1233.33 increments/s = 1.23333 per 1 ms sample = 80827.7 in 16.16.
  const DriveUnits units({.encoder_lines = 500, .gear_ratio = 3.7, .slow_loop_s = 0.001});
  EXPECT_EQ(units.VelocityToDrive(60.0), 80828);
  EXPECT_NEAR(units.DegreesPerSecond(80828), 60.0, 1e-3);
  // A 0.5 ms slow loop halves the units of the same speed.
  const DriveUnits fast({.encoder_lines = 500, .gear_ratio = 3.7, .slow_loop_s = 0.0005});
  EXPECT_EQ(fast.VelocityToDrive(60.0), 40414);
}

TEST(DriveUnits, OutputShaftRpmThroughDegreesPerSecondNoMinimumSpeedFloor) {
  const DriveUnits units({.encoder_lines = 500, .gear_ratio = 3.7, .slow_loop_s = 0.001});
  // 10 rpm at the output: 10 * 7400 / 60 increments per s, times 1 ms, in 16.16.
  EXPECT_EQ(units.VelocityToDrive(10.0 * kDegreesPerSecondPerRpm),
            std::lround(10 * 7400.0 / 60 * 0.001 * 65536));
  // A tiny velocity stays tiny: 1 unit (1/65536 increment per sample) and back.
  EXPECT_EQ(units.VelocityToDrive(units.DegreesPerSecond(1)), 1);
  EXPECT_EQ(units.VelocityToDrive(0.0001 * kDegreesPerSecondPerRpm),
            std::lround(0.0001 * 7400.0 / 60 * 0.001 * 65536));
}

TEST(DriveUnits, IposAccelerationIsIncrementsPerSampleSquaredInSixteenDotSixteen) {
  // 65536 units: 1 increment per (1 ms) sample squared = 1e6 increments/s^2.
  const DriveUnits units({.encoder_lines = 500, .gear_ratio = 3.7, .slow_loop_s = 0.001});
  EXPECT_NEAR(units.DegreesPerSecondSquared(65536), 1e6 / (7400.0 / 360), 1e-6);
  const DriveUnits generic(
      {.encoder_lines = 500, .gear_ratio = 3.7, .velocity = VelocityUnit::kIncrementsPerSecond});
  EXPECT_NEAR(generic.DegreesPerSecondSquared(7400), 360.0, 1e-9);
}

TEST(DriveUnits, ProfileVelocityAndAccelerationRoundTripInTheirUnsigned32Objects) {
  const DriveUnits units({.encoder_lines = 500, .gear_ratio = 3.7, .slow_loop_s = 0.001});
  // 1000 deg/s^2 = 20555.6 increments/s^2 = 0.0205556 increments per sample^2, in 16.16.
  EXPECT_EQ(units.AccelerationToDrive(1000.0), std::lround(1000 * 7400.0 / 360 * 1e-6 * 65536));
  EXPECT_NEAR(units.DegreesPerSecondSquared(units.AccelerationToDrive(1000.0)), 1000.0, 1.0);
  // Profile velocity has the units of 0x60FF, unsigned.
  EXPECT_EQ(units.ProfileVelocityToDrive(60.0), 80828u);
  EXPECT_EQ(units.ProfileVelocityToDrive(-60.0), 0u) << "no negative speed limit";
}

TEST(DriveUnits, ProfileValuesSaturateAtTheLargestThatFitsTheirThirtyTwoBits) {
  const DriveUnits units({.encoder_lines = 500, .gear_ratio = 3.7, .slow_loop_s = 0.001});
  EXPECT_EQ(units.ProfileVelocityToDrive(units.MaxProfileVelocity()), 0xFFFFFFFFu);
  EXPECT_EQ(units.ProfileVelocityToDrive(2 * units.MaxProfileVelocity()), 0xFFFFFFFFu);
  EXPECT_LT(units.ProfileVelocityToDrive(0.999 * units.MaxProfileVelocity()), 0xFFFFFFFFu);
  EXPECT_EQ(units.AccelerationToDrive(units.MaxProfileAcceleration()), 0xFFFFFFFFu);
  EXPECT_LT(units.AccelerationToDrive(0.999 * units.MaxProfileAcceleration()), 0xFFFFFFFFu);
  // A 2 ms slow loop: the same acceleration is 4 times the units (per sample squared).
  const DriveUnits slow({.encoder_lines = 500, .gear_ratio = 3.7, .slow_loop_s = 0.002});
  EXPECT_NEAR(slow.MaxProfileAcceleration(), units.MaxProfileAcceleration() / 4, 1.0);
}

TEST(DriveUnits, GenericVelocityIsIncrementsPerSecond) {
  const DriveUnits units(
      {.encoder_lines = 500, .gear_ratio = 3.7, .velocity = VelocityUnit::kIncrementsPerSecond});
  EXPECT_EQ(units.VelocityToDrive(360.0), 7400);
  EXPECT_NEAR(units.DegreesPerSecond(-3700), -180.0, 1e-9);
}

TEST(DriveUnits, RoundsToTheNearestUnitWithNoMinimumSpeedFloor) {
  const DriveUnits units(
      {.encoder_lines = 500, .gear_ratio = 1.0, .velocity = VelocityUnit::kIncrementsPerSecond});
  // 2000 increments per 360 deg: 0.05 deg/s is 0.28 increments/s, which rounds to 0, not 1.
  EXPECT_EQ(units.VelocityToDrive(0.05), 0);
  EXPECT_EQ(units.VelocityToDrive(-0.05), 0);
  EXPECT_EQ(units.VelocityToDrive(0.1), 1);  // 0.556 rounds up
  EXPECT_EQ(units.VelocityToDrive(-0.1), -1);
}

TEST(DriveUnits, SaturatesAtTheDrivesThirtyTwoBits) {
  const DriveUnits units({.encoder_lines = 10000, .gear_ratio = 100.0});
  EXPECT_EQ(units.PositionToDrive(1e12), 2147483647);
  EXPECT_EQ(units.PositionToDrive(-1e12), -2147483647 - 1);
}

}  // namespace
}  // namespace plexus::canopen
