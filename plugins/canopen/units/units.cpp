// Drive units to output-shaft degrees (units.h).
#include "canopen/units/units.h"

#include <cmath>
#include <limits>

namespace plexus::canopen {

namespace {

constexpr double kFixedPointOne = 65536.0;  // 16.16

std::int32_t RoundToInt32(double value) {
  constexpr double kMax = std::numeric_limits<std::int32_t>::max();
  constexpr double kMin = std::numeric_limits<std::int32_t>::min();
  if (!(value == value)) return 0;  // NaN
  return static_cast<std::int32_t>(std::llround(std::fmin(std::fmax(value, kMin), kMax)));
}

// NaN becomes 0: fmax returns its other argument.
std::uint32_t RoundToUnsigned32(double value) {
  constexpr double kMax = std::numeric_limits<std::uint32_t>::max();
  return static_cast<std::uint32_t>(std::llround(std::fmin(std::fmax(value, 0.0), kMax)));
}

}  // namespace

DriveUnits::DriveUnits(const UnitOptions& options)
    : options_(options),
      increments_per_degree_(options.encoder_lines * 4.0 * options.gear_ratio / 360.0),
      velocity_per_deg_s_(options.velocity == VelocityUnit::kIposFixedPoint
                              ? increments_per_degree_ * options.slow_loop_s * kFixedPointOne
                              : increments_per_degree_),
      acceleration_per_deg_s2_(options.velocity == VelocityUnit::kIposFixedPoint
                                   ? velocity_per_deg_s_ * options.slow_loop_s
                                   : increments_per_degree_) {}

double DriveUnits::Degrees(std::int64_t increments) const {
  return static_cast<double>(increments) / increments_per_degree_;
}

std::int32_t DriveUnits::PositionToDrive(double degrees) const {
  return RoundToInt32(degrees * increments_per_degree_);
}

double DriveUnits::DegreesPerSecond(std::int64_t velocity) const {
  return static_cast<double>(velocity) / velocity_per_deg_s_;
}

std::int32_t DriveUnits::VelocityToDrive(double degrees_per_second) const {
  return RoundToInt32(degrees_per_second * velocity_per_deg_s_);
}

double DriveUnits::DegreesPerSecondSquared(std::int64_t acceleration) const {
  return static_cast<double>(acceleration) / acceleration_per_deg_s2_;
}

std::uint32_t DriveUnits::ProfileVelocityToDrive(double degrees_per_second) const {
  return RoundToUnsigned32(degrees_per_second * velocity_per_deg_s_);
}

std::uint32_t DriveUnits::AccelerationToDrive(double degrees_per_second_squared) const {
  return RoundToUnsigned32(degrees_per_second_squared * acceleration_per_deg_s2_);
}

double DriveUnits::MaxProfileVelocity() const {
  return std::numeric_limits<std::uint32_t>::max() / velocity_per_deg_s_;
}

double DriveUnits::MaxProfileAcceleration() const {
  return std::numeric_limits<std::uint32_t>::max() / acceleration_per_deg_s2_;
}

}  // namespace plexus::canopen
