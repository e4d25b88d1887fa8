#include "hand/joint_angles/hand_joint_angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hand/simulated_hand/hand_model.h"
#include "plexus/testing/allocation_counter.h"

namespace plexus::hand {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

constexpr std::size_t Dof(std::string_view name) {
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    if (kDofs[dof].name == name) return dof;
  }
  return kDofCount;
}

// The simulated hand's mounting (its README, "Geometry"): the palm's board turned 90 deg about
// the palm's z, the thumb's base 60 deg about it before the swivel.
JointAngleCalibration SimulatedHandCalibration() {
  JointAngleCalibration calibration;
  calibration.sensor_to_segment[0] =
      Eigen::Quaterniond(Eigen::AngleAxisd(-90 * kDeg, Eigen::Vector3d::UnitZ()));
  calibration.zero_angle_rad[Dof("thumb_swivel")] = 60 * kDeg;
  return calibration;
}

TEST(HandJointAngles, TheLayoutsSharedPairIsTheIndexsSwivelAndBend) {
  const std::array<DofMethod, kDofCount> methods = DofMethods();
  EXPECT_EQ(methods[Dof("index_swivel")].method, AngleMethod::kZyx);
  EXPECT_EQ(methods[Dof("index_swivel")].partner, Dof("index_lower"));
  EXPECT_EQ(methods[Dof("index_lower")].method, AngleMethod::kZyx);
  EXPECT_EQ(methods[Dof("index_lower")].partner, Dof("index_swivel"));
  EXPECT_EQ(methods[Dof("thumb_upper")].method, AngleMethod::kNone);
  for (const std::string_view twist :
       {"thumb_swivel", "thumb_lower", "index_upper", "middle_lower", "middle_upper", "ring_lower",
        "ring_upper", "little_lower", "little_upper"}) {
    EXPECT_EQ(methods[Dof(twist)].method, AngleMethod::kTwist) << twist;
  }
}

// The simulated hand's kinematic chain, driven to a pose with every DOF bent and both swivels
// turned, in each placement: the angles from its sensors' orientations are its own angles.
TEST(HandJointAngles, AreTheSimulatedHandsAnglesInEveryPlacement) {
  for (const Placement placement :
       {Placement::kPalmDown, Placement::kUpright, Placement::kOnEdge}) {
    SCOPED_TRACE(static_cast<int>(placement));
    HandParameters parameters;
    parameters.placement = placement;
    HandModel model(parameters);
    DofArray setpoints;
    for (std::size_t dof = 0; dof < kDofCount; ++dof) setpoints[dof] = 9e4 - 6e3 * dof;
    model.Advance(setpoints, DofArray{}, 1.0);
    std::array<Eigen::Quaterniond, kSensorCount> q_earth_sensor;
    for (std::size_t id = 0; id < kSensorCount; ++id) {
      q_earth_sensor[id] = Eigen::Quaterniond(model.Sensor(id).orientation);
    }
    const std::array<double, kDofCount> angles =
        JointAnglesFrom(q_earth_sensor, SimulatedHandCalibration());
    for (std::size_t dof = 0; dof < kDofCount; ++dof) {
      if (dof == Dof("thumb_upper")) {
        EXPECT_TRUE(std::isnan(angles[dof]));
        continue;
      }
      EXPECT_GT(std::abs(model.angles()[dof]), 0.1) << kDofs[dof].name;  // a pose, not rest
      EXPECT_NEAR(angles[dof], model.angles()[dof], 1e-9) << kDofs[dof].name;
    }
  }
}

TEST(HandJointAngles, TheIndexsBendDoesNotLeakIntoItsSwivel) {
  // Swivelled 0.4 rad and bent 1.2 rad: the ZYX decomposition gives both, and the upper joint
  // (a twist about the lower phalanx's y) none of them.
  std::array<Eigen::Quaterniond, kSensorCount> q_earth_sensor;
  q_earth_sensor.fill(Eigen::Quaterniond::Identity());
  const Eigen::Quaterniond q_palm_index(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitY()));
  q_earth_sensor[*SensorId("index_lower")] = q_palm_index;
  q_earth_sensor[*SensorId("index_upper")] = q_palm_index;
  const std::array<double, kDofCount> angles =
      JointAnglesFrom(q_earth_sensor, JointAngleCalibration{});
  EXPECT_NEAR(angles[Dof("index_swivel")], 0.4, 1e-12);
  EXPECT_NEAR(angles[Dof("index_lower")], 1.2, 1e-12);
  EXPECT_NEAR(angles[Dof("index_upper")], 0.0, 1e-12);
}

TEST(HandJointAngles, ZeroAnglesAreSubtractedAndWrapped) {
  std::array<Eigen::Quaterniond, kSensorCount> q_earth_sensor;
  q_earth_sensor.fill(Eigen::Quaterniond::Identity());
  q_earth_sensor[*SensorId("middle_upper")] =
      Eigen::Quaterniond(Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitY()));
  JointAngleCalibration calibration;
  calibration.zero_angle_rad[Dof("middle_upper")] = -0.5;  // 3.5 rad: -2.78 after the wrap
  EXPECT_NEAR(JointAnglesFrom(q_earth_sensor, calibration)[Dof("middle_upper")],
              3.5 - 2 * std::numbers::pi, 1e-12);
}

TEST(HandJointAngles, AllocateNothing) {
  std::array<Eigen::Quaterniond, kSensorCount> q_earth_sensor;
  q_earth_sensor.fill(Eigen::Quaterniond::Identity());
  const JointAngleCalibration calibration = SimulatedHandCalibration();
  JointAnglesFrom(q_earth_sensor, calibration);  // the method table, made once
  plexus::testing::AllocationScope scope;
  const std::array<double, kDofCount> angles = JointAnglesFrom(q_earth_sensor, calibration);
  EXPECT_EQ(scope.allocations(), 0u);
  // Every board at the identity: the palm's segment is turned -90 deg from its board, so the
  // thumb's base is 90 deg from the palm, 30 deg from its zero pose.
  EXPECT_NEAR(angles[Dof("thumb_swivel")], 30 * kDeg, 1e-12);
}

}  // namespace
}  // namespace plexus::hand
