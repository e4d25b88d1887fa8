#include "hand/simulated_hand/simulated_hand.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::hand {
namespace {

using plexus::std_blocks::test::Sample;
using plexus::testing::ComponentHarness;
using ::testing::HasSubstr;

constexpr TimeNs kPeriod = 1'000'000;  // 1 kHz
constexpr std::size_t kMiddleUpper = 7;

msg::ChamberPressures Pressures(double pa) {
  msg::ChamberPressures p;
  for (double& v : p.gauge_pa()) v = pa;
  return p;
}

TEST(SimulatedHand, DeclaresAPortPerSensorNamedByTheLayout) {
  SimulatedHand hand;
  for (std::string_view name : kSensorNames) {
    EXPECT_NE(hand.FindPort("imu_" + std::string(name)), nullptr) << name;
    EXPECT_NE(hand.FindPort("truth_" + std::string(name)), nullptr) << name;
  }
  for (const Dof& dof : kDofs) {
    EXPECT_NE(hand.FindPort("setpoint_" + std::string(dof.name)), nullptr) << dof.name;
  }
  EXPECT_NE(hand.FindPort("setpoints"), nullptr);
  EXPECT_NE(hand.FindPort("pressures"), nullptr);
  EXPECT_NE(hand.FindPort("joint_angles"), nullptr);
}

// The component runs the model it is configured with: the same angles as HandModel fed alike.
TEST(SimulatedHand, JointAnglesAreTheModelsOnTheSetpoints) {
  ComponentHarness harness(std::make_unique<SimulatedHand>());
  ASSERT_TRUE(harness.Set("placement", "upright").ok());
  ASSERT_TRUE(harness.Start({.simulated = true}).ok());
  HandModel model({.placement = Placement::kUpright});
  DofArray setpoints;
  setpoints.fill(9e4);
  for (int k = 0; k <= 1000; ++k) {
    harness.Feed("setpoints", Pressures(9e4));
    ASSERT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
    if (k > 0) model.Advance(setpoints, DofArray{}, 1e-3);
  }
  const auto& angles = harness.Latest<msg::HandJointAngles>("joint_angles");
  for (std::size_t dof = 0; dof < kDofCount; ++dof) {
    EXPECT_DOUBLE_EQ(angles.rad()[dof], model.angles()[dof]) << dof;
  }
  EXPECT_GT(angles.rad()[kMiddleUpper], 0.5);
}

// A DOF's own Scalar input overrides its channel of `setpoints`.
TEST(SimulatedHand, ADofsScalarSetpointOverridesTheVector) {
  ComponentHarness harness(std::make_unique<SimulatedHand>());
  ASSERT_TRUE(harness.Set("pressure_noise", "0").ok());
  ASSERT_TRUE(harness.Start({.simulated = true}).ok());
  for (int k = 0; k <= 500; ++k) {
    harness.Feed("setpoints", Pressures(5e4));
    harness.Feed("setpoint_middle_upper", Sample(1.5e5));
    ASSERT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
  }
  const auto& p = harness.Latest<msg::ChamberPressures>("pressures");
  EXPECT_NEAR(p.gauge_pa()[kMiddleUpper], 1.5e5, 1.0);
  EXPECT_NEAR(p.gauge_pa()[kMiddleUpper - 1], 5e4, 1.0);
}

// The disturbance changes the field of its sensor only, from its start on.
TEST(SimulatedHand, MagneticDisturbanceReachesOneSensorFromItsStart) {
  ComponentHarness harness(std::make_unique<SimulatedHand>());
  ASSERT_TRUE(harness.Set("magnetometer_noise", "0").ok());
  ASSERT_TRUE(harness.Set("disturbance_sensor", "ring_lower").ok());
  ASSERT_TRUE(harness.Set("disturbance_start", "0.5").ok());
  ASSERT_TRUE(harness.Start({.simulated = true}).ok());
  const auto norm = [&](const char* port) {
    const auto& m = harness.Latest<msg::ImuSample>(port).magnetic_field();
    return std::sqrt(m.x() * m.x() + m.y() * m.y() + m.z() * m.z());
  };
  for (int k = 0; k <= 1000; ++k) {
    ASSERT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
    if (k == 490) {
      EXPECT_NEAR(norm("imu_ring_lower"), 48.0, 1e-9);
    }
  }
  EXPECT_GT(std::abs(norm("imu_ring_lower") - 48.0), 1.0);
  EXPECT_NEAR(norm("imu_ring_upper"), 48.0, 1e-9);
}

TEST(SimulatedHand, RefusesAnUnknownSensorListingTheChoices) {
  ComponentHarness harness(std::make_unique<SimulatedHand>());
  const Status status = harness.Set("disturbance_sensor", "thumb_upper");
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("thumb_lower"));
}

TEST(SimulatedHand, NonFiniteSetpointIsAnErrorNamingTheDof) {
  ComponentHarness harness(std::make_unique<SimulatedHand>());
  ASSERT_TRUE(harness.Start({.simulated = true}).ok());
  harness.Feed("setpoint_index_upper", Sample(std::nan("")));
  EXPECT_EQ(harness.Step(0), StepResult::kError);
}

TEST(SimulatedHand, StepsAllocateNothing) {
  ComponentHarness hand(std::make_unique<SimulatedHand>());
  ASSERT_TRUE(hand.Set("disturbance_sensor", "index_upper").ok());
  ASSERT_TRUE(hand.Set("disturbance_start", "0.2").ok());
  ASSERT_TRUE(hand.Set("external_torque_dof", "ring_upper").ok());
  ASSERT_TRUE(hand.Set("external_torque_start", "0.3").ok());
  ASSERT_TRUE(hand.Start({.simulated = true}).ok());
  hand.Step(0);
  const std::uint64_t allocations = std_blocks::test::AllocationsInSteps(
      hand, 1000, kPeriod, kPeriod,
      [&](int k) { hand.Feed("setpoints", Pressures(1e5 + 5e4 * std::sin(0.01 * k))); });
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace plexus::hand
