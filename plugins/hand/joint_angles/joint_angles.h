// File: hand/joint_angles/joint_angles.h
//
// hand/JointAngles: the eleven sensors' orientation estimates in (orientation/FingerMekf's, or
// any estimator's), the twelve joint angles out as one HandJointAngles (hand_joint_angles.h),
// NaN for the upper thumb phalanx, which has no sensor. The mounting of each board on its
// segment and each DOF's zero-pose angle are parameters. README.md lists them and why.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hand/joint_angles/hand_joint_angles.h"
#include "orientation/estimator_component/stamp_matcher.h"
#include "plexus/component.h"
#include "plexus/msg/hand.h"
#include "plexus/msg/orientation.h"

namespace plexus::hand {

class JointAngles final : public Component {
 public:
  JointAngles();

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

  const Input<msg::OrientationEstimate>& estimate(std::size_t sensor) const {
    return *estimates_[sensor];
  }
  const Output<msg::HandJointAngles>& joint_angles() const { return joint_angles_; }

  // Since activation: estimates that found no partners of their stamp (stamp_matcher.h), and
  // stamps with an estimate that was not a unit quaternion; neither gives angles.
  std::uint64_t unmatched_estimates() const { return matcher_.dropped(); }
  // Since activation: estimates missing from a set of angles (their DOF are NaN in it).
  std::uint64_t missing_estimates() const { return matcher_.missing(); }
  std::uint64_t invalid_estimates() const { return invalid_estimates_; }

 private:
  void Process(const std::array<msg::OrientationEstimate, kSensorCount>& estimates,
               const std::array<bool, kSensorCount>& present);

  std::array<const std::vector<double>*, kSensorCount> mountings_{};
  const std::vector<double>& zero_angles_rad_;
  const double& max_stamp_skew_s_;
  const double& frame_span_s_;
  std::array<Input<msg::OrientationEstimate>*, kSensorCount> estimates_{};
  Output<msg::HandJointAngles>& joint_angles_;

  JointAngleCalibration calibration_;
  orientation::StampMatcher<msg::OrientationEstimate, kSensorCount> matcher_;
  std::array<msg::OrientationEstimate, kSensorCount> matched_{};
  std::array<bool, kSensorCount> present_{};
  std::uint64_t invalid_estimates_ = 0;
};

}  // namespace plexus::hand
