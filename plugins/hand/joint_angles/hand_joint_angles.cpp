#include "hand/joint_angles/hand_joint_angles.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "orientation/joint_angle/euler_zyx.h"
#include "orientation/joint_angle/swing_twist.h"

namespace plexus::hand {

namespace {

Eigen::Vector3d AxisOf(JointAxis axis) {
  return axis == JointAxis::kZ ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
}

double Wrapped(double angle) {
  constexpr double kPi = std::numbers::pi;
  angle = std::remainder(angle, 2.0 * kPi);  // [-pi, pi]
  return angle <= -kPi ? kPi : angle;
}

}  // namespace

std::array<DofMethod, kDofCount> DofMethods() {
  std::array<DofMethod, kDofCount> methods{};
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const Dof& d = kDofs[dof];
    if (!d.parent_sensor || !d.child_sensor) continue;
    methods[dof].method = AngleMethod::kTwist;
    for (std::size_t other = 0; other < kDofCount; ++other) {
      const Dof& o = kDofs[other];
      if (other != dof && o.parent_sensor == d.parent_sensor && o.child_sensor == d.child_sensor &&
          o.axis != d.axis) {
        methods[dof] = {.method = AngleMethod::kZyx, .partner = other};
      }
    }
  }
  return methods;
}

std::array<double, kDofCount> JointAnglesFrom(
    const std::array<Eigen::Quaterniond, kSensorCount>& q_earth_sensor,
    const JointAngleCalibration& calibration) {
  static const std::array<DofMethod, kDofCount> kMethods = DofMethods();
  std::array<double, kDofCount> angles;
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const Dof& d = kDofs[dof];
    if (kMethods[dof].method == AngleMethod::kNone) {
      angles[dof] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    const std::size_t parent = *d.parent_sensor;
    const std::size_t child = *d.child_sensor;
    const Eigen::Quaterniond q_parent_child = orientation::RelativeRotation(
        q_earth_sensor[parent] * calibration.sensor_to_segment[parent],
        q_earth_sensor[child] * calibration.sensor_to_segment[child]);
    double angle = 0.0;
    if (kMethods[dof].method == AngleMethod::kZyx) {
      const orientation::EulerZyx zyx = orientation::DecomposeZyx(q_parent_child);
      angle = d.axis == JointAxis::kZ ? zyx.z : zyx.y;
    } else {
      angle = orientation::DecomposeAbout(q_parent_child, AxisOf(d.axis)).angle;
    }
    angles[dof] = Wrapped(angle - calibration.zero_angle_rad[dof]);
  }
  return angles;
}

}  // namespace plexus::hand
