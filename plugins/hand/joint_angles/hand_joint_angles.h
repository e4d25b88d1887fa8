// File: hand/joint_angles/hand_joint_angles.h
//
// The hand's twelve joint angles from its eleven sensors' orientations, by the layout's DOF map
// (../layout/hand_layout.h): per DOF the child segment's rotation relative to its parent segment,
// q_pc = conj(q_np) q_nc with q_ns = q_n,sensor q_sensor,segment; a DOF alone on its pair of
// segments is the twist about its axis (swing-twist), the two DOF that share a pair (the index's
// swivel about z and its bend about y) the ZYX decomposition of q_pc. Minus each DOF's angle in
// the zero pose. README.md gives the equations and the choices. Eigen only.
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "hand/layout/hand_layout.h"

namespace plexus::hand {

struct JointAngleCalibration {
  // q_sensor,segment per sensor (layout ids): the segment's frame in its board's; identity when
  // the board's axes are the segment's.
  std::array<Eigen::Quaterniond, kSensorCount> sensor_to_segment;
  // Each DOF's angle when the hand is in its zero pose, rad, subtracted (the thumb's base is
  // turned about the palm's z before its swivel, which the segment frames do not undo).
  std::array<double, kDofCount> zero_angle_rad{};

  JointAngleCalibration() { sensor_to_segment.fill(Eigen::Quaterniond::Identity()); }
};

// What each DOF's angle comes from: a twist, or one angle of a ZYX decomposition shared with the
// DOF `partner` (the other axis on the same parent and child), or nothing (no sensor).
enum class AngleMethod { kTwist, kZyx, kNone };
struct DofMethod {
  AngleMethod method = AngleMethod::kNone;
  std::size_t partner = 0;  // kZyx only
};
// From the layout alone.
std::array<DofMethod, kDofCount> DofMethods();

// The twelve angles, rad in (-pi, pi], layout order; NaN for a DOF without sensors.
// q_earth_sensor: each sensor's sensor-to-earth orientation (unit).
std::array<double, kDofCount> JointAnglesFrom(
    const std::array<Eigen::Quaterniond, kSensorCount>& q_earth_sensor,
    const JointAngleCalibration& calibration);

}  // namespace plexus::hand
