#include "hand/joint_angles/joint_angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "orientation/estimator_component/message_conversion.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::hand {
namespace {

using testing::ComponentHarness;

constexpr TimeNs kPeriod = 10'000'000;

msg::OrientationEstimate EstimateAt(const Eigen::Quaterniond& q, TimeNs stamp_ns) {
  return orientation::MakeEstimate(static_cast<std::uint64_t>(stamp_ns), q, std::nullopt);
}

// The eleven sensors with the index swivelled by `swivel` and its upper phalanx bent by `bend`,
// every other sensor at the palm's (identity) orientation.
void FeedPose(ComponentHarness& harness, double swivel, double bend, TimeNs stamp_ns) {
  auto& component = harness.component<JointAngles>();
  const Eigen::Quaterniond index(Eigen::AngleAxisd(swivel, Eigen::Vector3d::UnitZ()));
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    if (kSensorNames[id] == "index_lower") q = index;
    if (kSensorNames[id] == "index_upper") {
      q = index * Eigen::AngleAxisd(bend, Eigen::Vector3d::UnitY());
    }
    harness.Feed(component.estimate(id), EstimateAt(q, stamp_ns));
  }
}

TEST(JointAngles, WritesTheTwelveAnglesOfTheEstimates) {
  ComponentHarness harness(std::make_unique<JointAngles>());
  // A zero pose with the little finger's upper joint at 0.1 rad: subtracted.
  ASSERT_TRUE(harness.Set("zero_angles_rad", "[0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.1]").ok());
  ASSERT_TRUE(harness.Start().ok());
  FeedPose(harness, 0.3, 0.9, kPeriod);
  ASSERT_EQ(harness.Step(kPeriod), StepResult::kOk);
  const msg::HandJointAngles& angles =
      harness.Latest(harness.component<JointAngles>().joint_angles());
  EXPECT_EQ(angles.header().stamp_ns(), static_cast<std::uint64_t>(kPeriod));
  EXPECT_NEAR(angles.rad()[3], 0.3, 1e-12);    // index_swivel
  EXPECT_NEAR(angles.rad()[4], 0.0, 1e-12);    // index_lower
  EXPECT_NEAR(angles.rad()[5], 0.9, 1e-12);    // index_upper
  EXPECT_NEAR(angles.rad()[11], -0.1, 1e-12);  // little_upper, minus its zero
  EXPECT_TRUE(std::isnan(angles.rad()[2]));    // thumb_upper: no sensor
}

TEST(JointAngles, TheMountingTurnsASensorIntoItsSegment) {
  ComponentHarness harness(std::make_unique<JointAngles>());
  // The index's upper board turned 90 deg about z on its phalanx: its estimate is turned so,
  // and the mounting undoes it.
  ASSERT_TRUE(
      harness.Set("mounting_index_upper", "[0.7071067811865476, 0, 0, 0.7071067811865476]").ok());
  ASSERT_TRUE(harness.Start().ok());
  auto& component = harness.component<JointAngles>();
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    if (kSensorNames[id] == "index_upper") {
      q = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitZ());
    }
    harness.Feed(component.estimate(id), EstimateAt(q, kPeriod));
  }
  ASSERT_EQ(harness.Step(kPeriod), StepResult::kOk);
  EXPECT_NEAR(harness.Latest(component.joint_angles()).rad()[5], 0.7, 1e-12);
}

TEST(JointAngles, AnglesComeOnlyFromElevenEstimatesOfOneStamp) {
  ComponentHarness harness(std::make_unique<JointAngles>());
  ASSERT_TRUE(harness.Start().ok());
  auto& component = harness.component<JointAngles>();
  // Ten of the first stamp, then the ring's lower phalanx's of the second: nothing complete,
  // and the ring's lower estimate of the first stamp may still come.
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    if (id == 7) continue;
    harness.Feed(component.estimate(id), EstimateAt(Eigen::Quaterniond::Identity(), kPeriod));
  }
  harness.Feed(component.estimate(7), EstimateAt(Eigen::Quaterniond::Identity(), 2 * kPeriod));
  ASSERT_EQ(harness.Step(2 * kPeriod), StepResult::kOk);
  EXPECT_EQ(harness.Written(component.joint_angles()), 0u);
  // The second stamp's palm estimate: the first stamp is given up on, the ring's lower sensor
  // missing from it (its two DOF NaN, the others' angles there); the second stamp complete.
  FeedPose(harness, 0.2, 0.0, 2 * kPeriod);
  ASSERT_EQ(harness.Step(2 * kPeriod), StepResult::kOk);
  ASSERT_EQ(harness.Written(component.joint_angles()), 2u);
  const msg::HandJointAngles& angles = harness.Latest(component.joint_angles());
  EXPECT_EQ(angles.header().stamp_ns(), static_cast<std::uint64_t>(2 * kPeriod));
  EXPECT_NEAR(angles.rad()[3], 0.2, 1e-12);  // index_swivel
  EXPECT_EQ(component.missing_estimates(), 1u);
  EXPECT_EQ(component.unmatched_estimates(), 0u);
}

TEST(JointAngles, AMissingSensorsDofAreNaNAndOnlyThey) {
  ComponentHarness harness(std::make_unique<JointAngles>());
  ASSERT_TRUE(harness.Start().ok());
  auto& component = harness.component<JointAngles>();
  const std::size_t ring_lower = *SensorId("ring_lower");
  for (int k = 1; k <= 2; ++k) {
    for (std::size_t id = 0; id < kSensorCount; ++id) {
      if (id == ring_lower) continue;
      harness.Feed(component.estimate(id), EstimateAt(Eigen::Quaterniond::Identity(), k * kPeriod));
    }
    ASSERT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
  }
  ASSERT_EQ(harness.Written(component.joint_angles()), 1u);
  const msg::HandJointAngles& angles = harness.Latest(component.joint_angles());
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    const bool uses_it =
        kDofs[dof].parent_sensor == ring_lower || kDofs[dof].child_sensor == ring_lower;
    EXPECT_EQ(std::isnan(angles.rad()[dof]), uses_it || kDofs[dof].name == "thumb_upper")
        << kDofs[dof].name;
  }
}

TEST(JointAngles, AHubFrameReadOneSensorAfterAnotherPairsByFrame) {
  // hand_hub_sim's timing: sensor i read 0.8 ms after sensor i - 1, a frame every 10 ms; the
  // little finger's upper phalanx bent 0.1 rad more in each frame. With the span set each set of
  // angles is its frame's; with the default window about the palm's stamp alone the little
  // finger's estimates (7.2 and 8 ms after their palm, 2.8 and 2 ms before the next) pair with the
  // next frame's palm: a frame late.
  for (const bool span : {true, false}) {
    ComponentHarness harness(std::make_unique<JointAngles>());
    if (span) {
      ASSERT_TRUE(harness.Set("frame_span_s", "0.008").ok());
    }
    ASSERT_TRUE(harness.Start().ok());
    auto& component = harness.component<JointAngles>();
    for (int k = 1; k <= 4; ++k) {
      for (std::size_t id = 0; id < kSensorCount; ++id) {
        const Eigen::Quaterniond q(Eigen::AngleAxisd(
            kSensorNames[id] == "little_upper" ? 0.1 * k : 0.0, Eigen::Vector3d::UnitY()));
        harness.Feed(component.estimate(id),
                     EstimateAt(q, k * kPeriod + static_cast<TimeNs>(id) * 800'000));
      }
      ASSERT_EQ(harness.Step(k * kPeriod + 8'000'000), StepResult::kOk);
    }
    ASSERT_GE(harness.Written(component.joint_angles()), 3u);
    const msg::HandJointAngles& angles = harness.Latest(component.joint_angles());
    const double frame = static_cast<double>(angles.header().stamp_ns()) / kPeriod;
    const double little_upper = std::abs(angles.rad()[kDofCount - 1]);
    if (span) {
      EXPECT_NEAR(little_upper, 0.1 * frame, 1e-9);
      EXPECT_EQ(component.missing_estimates(), 0u);
    } else {
      EXPECT_NEAR(little_upper, 0.1 * (frame - 1), 1e-9);
    }
  }
}

TEST(JointAngles, RefusesAWindowThatCannotHoldItsFrame) {
  ComponentHarness harness(std::make_unique<JointAngles>());
  ASSERT_TRUE(harness.Set("frame_span_s", "0.02").ok());
  const Status status = harness.Start();
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("max_stamp_skew_s 0.005000 s is less than half of frame_span_s "
                                  "0.020000 s"),
            std::string::npos)
      << status.message();
}

TEST(JointAngles, RefusesAMountingThatIsNoRotation) {
  ComponentHarness harness(std::make_unique<JointAngles>());
  ASSERT_TRUE(harness.Set("mounting_ring_lower", "[0, 0, 0, 0]").ok());
  const Status status = harness.Start();
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("mounting_ring_lower"), std::string::npos) << status.message();
}

TEST(JointAngles, StepsWithoutAllocating) {
  ComponentHarness harness(std::make_unique<JointAngles>());
  ASSERT_TRUE(harness.Start().ok());
  EXPECT_EQ(std_blocks::test::AllocationsInSteps(
                harness, 100, kPeriod, kPeriod,
                [&](int k) { FeedPose(harness, 0.01 * k, 0.02 * k, (k + 1) * kPeriod); }),
            0u);
  EXPECT_EQ(harness.Written(harness.component<JointAngles>().joint_angles()), 100u);
}

}  // namespace
}  // namespace plexus::hand
