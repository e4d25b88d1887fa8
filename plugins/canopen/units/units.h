// File: canopen/units/units.h
//
// Drive units to output-shaft degrees and back, one definition for both sides of the bus: the
// master's canopen/Cia402Drive and the simulated iPOS drive (ipos_sim/). Position is in encoder
// increments on the motor side of the gearbox (quadrature: 4 per encoder line); one output-shaft
// revolution is lines * 4 * gear_ratio increments. Velocity depends on the profile:
//   - ipos: Technosoft internal units, increments per slow-loop sample in 16.16 fixed point
//     (65536 = 1 increment per sample of `slow_loop_s`), for 0x606C and 0x60FF alike, and
//     acceleration (0x6083, 0x6084) in increments per sample squared, 16.16;
//   - generic: increments per second (per second squared: CiA 402 without a factor group).
// So, with N = lines * 4 * gear_ratio:
//   degrees = increments * 360 / N
//   deg/s   = iu / 65536 / slow_loop_s * 360 / N      (ipos)
//   deg/s   = iu * 360 / N                            (generic)
// Conversions to the drive round to the nearest unit and have no minimum-speed floor: a command
// below half a unit is 0, not one unit (unlike the lab code this replaces).
//
// Example (an iPOS with a 500-line encoder, 3.7:1 gear, 1 ms slow loop):
//   DriveUnits units({.encoder_lines = 500, .gear_ratio = 3.7, .slow_loop_s = 0.001,
//                     .velocity = VelocityUnit::kIposFixedPoint});
//   units.Degrees(7400) == 360.0;  units.VelocityToDrive(60.0) == 80828 (10 rpm at the output)
//   units.VelocityToDrive(10 * kDegreesPerSecondPerRpm) == 80828
//   units.AccelerationToDrive(1000.0) == 1347  (1000 deg/s^2: 0.0206 increments per sample^2)
#pragma once

#include <cstdint>

namespace plexus::canopen {

inline constexpr double kDegreesPerSecondPerRpm = 6.0;  // 360 degrees per 60 s

enum class VelocityUnit : std::uint8_t {
  kIposFixedPoint,       // increments per slow-loop sample, 16.16
  kIncrementsPerSecond,  // CiA 402 without a factor group
};

struct UnitOptions {
  double encoder_lines = 2000;  // lines per motor revolution; increments are 4 per line
  double gear_ratio = 1.0;      // motor revolutions per output-shaft revolution
  double slow_loop_s = 0.001;   // the iPOS slow-loop sampling period
  VelocityUnit velocity = VelocityUnit::kIposFixedPoint;
};

class DriveUnits {
 public:
  explicit DriveUnits(const UnitOptions& options);

  double Degrees(std::int64_t increments) const;
  // Rounded to the nearest increment, saturated to int32 (0x607A's type).
  std::int32_t PositionToDrive(double degrees) const;
  double DegreesPerSecond(std::int64_t velocity) const;
  // Rounded to the nearest unit, saturated to int32 (0x60FF's type).
  std::int32_t VelocityToDrive(double degrees_per_second) const;
  // Profile acceleration and deceleration (0x6083, 0x6084) in deg/s^2.
  double DegreesPerSecondSquared(std::int64_t acceleration) const;
  // Profile velocity (0x6081) and acceleration/deceleration (0x6083, 0x6084), all UNSIGNED32:
  // rounded to the nearest unit, saturated to 0..0xFFFFFFFF. The Max* values are the largest
  // that fit, for a configuration check to refuse a parameter before it is saturated.
  std::uint32_t ProfileVelocityToDrive(double degrees_per_second) const;
  std::uint32_t AccelerationToDrive(double degrees_per_second_squared) const;
  double MaxProfileVelocity() const;      // deg/s
  double MaxProfileAcceleration() const;  // deg/s^2

  double increments_per_degree() const { return increments_per_degree_; }
  // Drive velocity units per deg/s.
  double velocity_units_per_degree_per_second() const { return velocity_per_deg_s_; }
  const UnitOptions& options() const { return options_; }

 private:
  UnitOptions options_;
  double increments_per_degree_;
  double velocity_per_deg_s_;
  double acceleration_per_deg_s2_;
};

}  // namespace plexus::canopen
