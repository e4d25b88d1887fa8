// File: orientation/joint_angle/euler_zyx.h
//
// The angles of a two-axis joint that turns about its parent's z and then about the turned y (a
// finger's swivel, then its bend): the ZYX (yaw-pitch-roll) decomposition of the relative
// rotation R_pc = R_z(alpha) R_y(beta) R_x(gamma). Extracting each angle by swing-twist alone
// would couple them once the finger is both swivelled and bent; this does not. Eigen only.
#pragma once

#include <Eigen/Geometry>

namespace plexus::orientation {

struct EulerZyx {
  double z = 0.0;  // alpha, rad in (-pi, pi]
  double y = 0.0;  // beta, rad in [-pi/2, pi/2]
  double x = 0.0;  // gamma, rad in (-pi, pi]: 0 for a joint with only the two axes
};

// alpha = atan2(R10, R00), beta = atan2(-R20, hypot(R00, R10)), gamma = atan2(R21, R22), from
// the normalised q. At beta = +-pi/2 (gimbal lock) alpha and gamma are not unique: gamma is
// then 0 and alpha carries their combination.
EulerZyx DecomposeZyx(const Eigen::Quaterniond& q_parent_child);

}  // namespace plexus::orientation
