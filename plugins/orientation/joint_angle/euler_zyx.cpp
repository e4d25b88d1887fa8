#include "orientation/joint_angle/euler_zyx.h"

#include <cmath>
#include <numbers>

namespace plexus::orientation {

namespace {

// atan2 gives [-pi, pi]; -pi is the same angle as pi, written as pi like swing_twist.h does.
double Wrapped(double angle) { return angle <= -std::numbers::pi ? std::numbers::pi : angle; }

}  // namespace

EulerZyx DecomposeZyx(const Eigen::Quaterniond& q_parent_child) {
  const Eigen::Matrix3d r = q_parent_child.normalized().toRotationMatrix();
  const double cos_y = std::hypot(r(0, 0), r(1, 0));
  // Below this the first column has no heading left in double precision: gimbal lock.
  constexpr double kLocked = 1e-12;
  if (cos_y < kLocked) {
    // R = R_z(alpha) R_y(+-pi/2) with gamma 0: R01 = -sin(alpha), R11 = cos(alpha).
    return {
        .z = Wrapped(std::atan2(-r(0, 1), r(1, 1))), .y = std::atan2(-r(2, 0), cos_y), .x = 0.0};
  }
  return {.z = Wrapped(std::atan2(r(1, 0), r(0, 0))),
          .y = std::atan2(-r(2, 0), cos_y),
          .x = Wrapped(std::atan2(r(2, 1), r(2, 2)))};
}

}  // namespace plexus::orientation
