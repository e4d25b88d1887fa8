#include "neck/tilt/tilt.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace plexus::neck {

Eigen::Vector3d UpInSensor(const Eigen::Quaterniond& sensor_to_earth) {
  return sensor_to_earth.conjugate() * Eigen::Vector3d::UnitZ();
}

PitchRoll PitchRollOf(const Eigen::Vector3d& up_in_sensor) {
  const Eigen::Vector3d u = up_in_sensor.normalized();
  return {.pitch_rad = -std::asin(std::clamp(u.x(), -1.0, 1.0)),
          .roll_rad = std::atan2(u.y(), u.z())};
}

Eigen::Vector3d UpFrom(const PitchRoll& angles) {
  const double c = std::cos(angles.pitch_rad);
  return {-std::sin(angles.pitch_rad), c * std::sin(angles.roll_rad),
          c * std::cos(angles.roll_rad)};
}

void PitchRollMean::Add(const PitchRoll& sample) {
  ++count_;
  const double i = static_cast<double>(count_);
  mean_.pitch_rad = mean_.pitch_rad / i * (i - 1.0) + sample.pitch_rad / i;
  mean_.roll_rad = mean_.roll_rad / i * (i - 1.0) + sample.roll_rad / i;
}

double WrapToFullTurn(double angle_rad) {
  constexpr double kTurn = 2.0 * std::numbers::pi;
  double wrapped = std::fmod(angle_rad, kTurn);
  if (wrapped < 0.0) wrapped += kTurn;
  // A tiny negative angle rounds up to a whole turn, which is 0.
  return wrapped < kTurn ? wrapped : 0.0;
}

TipAxisConversion::TipAxisConversion(const PitchRoll& offset, double sensor_x_azimuth_rad)
    : sensor_to_platform_(
          Eigen::Quaterniond::FromTwoVectors(UpFrom(offset), Eigen::Vector3d::UnitZ())),
      sensor_x_azimuth_rad_(sensor_x_azimuth_rad) {}

NeckAngles TipAxisConversion::operator()(const Eigen::Vector3d& up_in_sensor) const {
  const Eigen::Vector3d u = sensor_to_platform_ * up_in_sensor;
  const double horizontal = std::hypot(u.x(), u.y());
  NeckAngles angles{.inclination_rad = std::atan2(horizontal, u.z())};
  // The platform leans away from where up points in its own frame.
  if (horizontal > 0.0) {
    angles.orientation_rad = WrapToFullTurn(std::atan2(-u.y(), -u.x()) + sensor_x_azimuth_rad_);
  }
  return angles;
}

NeckAngles PaperConversion(const PitchRoll& measured, const PitchRoll& offset,
                           double sensor_x_azimuth_rad) {
  const double theta = measured.pitch_rad - offset.pitch_rad;  // eq. 8
  const double phi = measured.roll_rad - offset.roll_rad;      // eq. 9
  // Eq. 11: the platform's z axis as the third column of eq. 10 with yaw 0.
  const Eigen::Vector3d r(std::sin(theta) * std::cos(phi), -std::sin(phi),
                          std::cos(theta) * std::cos(phi));
  NeckAngles angles{.inclination_rad = std::acos(std::clamp(r.z() / r.norm(), -1.0, 1.0))};
  const double horizontal = std::hypot(r.x(), r.y());
  if (horizontal > 0.0) {
    const double x = std::acos(std::clamp(r.x() / horizontal, -1.0, 1.0));  // eq. 15
    angles.orientation_rad =
        WrapToFullTurn((phi < 0.0 ? x : 2.0 * std::numbers::pi - x) + sensor_x_azimuth_rad);
  }
  return angles;
}

}  // namespace plexus::neck
