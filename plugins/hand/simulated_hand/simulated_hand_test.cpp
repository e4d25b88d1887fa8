#include "hand/simulated_hand/simulated_hand.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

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

// A silent sensor writes no IMU sample in its window, the others and its truth go on; `all` is
// the hub gone quiet. Samples come at 100 Hz: k % 10 == 0 at 1 kHz.
TEST(SimulatedHand, ASilentSensorWritesNoImuSampleInItsWindow) {
  for (const char* silent : {"ring_lower", "all"}) {
    ComponentHarness harness(std::make_unique<SimulatedHand>());
    ASSERT_TRUE(harness.Set("silent_sensor", silent).ok());
    ASSERT_TRUE(harness.Set("silent_start", "0.3").ok());
    ASSERT_TRUE(harness.Set("silent_duration", "0.2").ok());
    ASSERT_TRUE(harness.Start({.simulated = true}).ok());
    for (int k = 0; k < 1000; ++k) ASSERT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
    const std::uint64_t ring = harness.Written("imu_ring_lower");
    const std::uint64_t palm = harness.Written("imu_palm");
    const std::uint64_t truth = harness.Written("truth_ring_lower");
    EXPECT_EQ(ring, 80u) << silent;  // 100 samples but the 20 of [0.3, 0.5) s
    EXPECT_EQ(palm, std::string(silent) == "all" ? 80u : 100u) << silent;
    EXPECT_EQ(truth, 100u) << silent;
  }
}

Eigen::Vector3d VectorOf(const msg::Axes3& a) { return {a.x(), a.y(), a.z()}; }

// A stuck sensor repeats the bytes of its last sample before the window, with new stamps, while
// the hand moves; the other sensors go on, and so does it after the window.
TEST(SimulatedHand, AStuckSensorRepeatsItsLastSampleInItsWindow) {
  ComponentHarness harness(std::make_unique<SimulatedHand>());
  ASSERT_TRUE(harness.Set("stuck_sensor", "ring_upper").ok());
  ASSERT_TRUE(harness.Set("stuck_start", "0.3").ok());
  ASSERT_TRUE(harness.Set("stuck_duration", "0.2").ok());
  ASSERT_TRUE(harness.Start({.simulated = true}).ok());
  msg::ImuSample before;
  msg::ImuSample neighbour_before;
  for (int k = 0; k < 600; ++k) {
    harness.Feed("setpoints", Pressures(1e5 * k / 600.0));
    ASSERT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
    if (k % 10 != 0) continue;  // the IMUs write at 100 Hz
    const auto& ring = harness.Latest<msg::ImuSample>("imu_ring_upper");
    const auto& neighbour = harness.Latest<msg::ImuSample>("imu_ring_lower");
    ASSERT_EQ(ring.header().stamp_ns(), static_cast<std::uint64_t>(k * kPeriod)) << k;
    if (k == 290) {
      before = ring;
      neighbour_before = neighbour;
    }
    if (k < 300) continue;
    msg::ImuSample same_header = ring;  // the output numbers its samples in seq
    same_header.header() = before.header();
    EXPECT_EQ(same_header == before, k < 500) << k;
    EXPECT_NE(VectorOf(neighbour.angular_velocity()), VectorOf(neighbour_before.angular_velocity()))
        << k;
  }
}

// At rest the IMU measures what its truth port says, plus a bias constant in time: gravity in
// the true sensor frame, the field with its norm and dip, and no rotation; the noise has the
// standard deviation asked for.
TEST(SimulatedHand, ImuAtRestIsTheTruthPlusBiasAndNoise) {
  ComponentHarness harness(std::make_unique<SimulatedHand>());
  ASSERT_TRUE(harness.Set("placement", "on_edge").ok());
  ASSERT_TRUE(harness.Set("gyro_noise", "0.01").ok());
  ASSERT_TRUE(harness.Start({.simulated = true, .seed = 3}).ok());
  for (int k = 0; k <= 2000; ++k) ASSERT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
  // From 2 s, averaged over 4 s at 100 Hz: mean (the bias) and spread of each measurement.
  constexpr int kSamples = 400;
  Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero(), force_sum = Eigen::Vector3d::Zero();
  double gyro_square = 0;
  Eigen::Matrix3d truth;
  for (int k = 2001; k <= 2000 + 10 * kSamples; ++k) {
    ASSERT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
    if (k % 10 != 0) continue;
    const auto& imu = harness.Latest<msg::ImuSample>("imu_little_upper");
    gyro_sum += VectorOf(imu.angular_velocity());
    gyro_square += VectorOf(imu.angular_velocity()).squaredNorm();
    force_sum += VectorOf(imu.specific_force());
    const auto& q = harness.Latest<msg::OrientationEstimate>("truth_little_upper").orientation();
    truth = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
    EXPECT_TRUE(
        std::isnan(harness.Latest<msg::OrientationEstimate>("truth_little_upper").covariance()[0]));
  }
  const Eigen::Vector3d gyro_mean = gyro_sum / kSamples;
  const Eigen::Vector3d expected_force = truth.transpose() * Eigen::Vector3d(0, 0, kGravity);
  // Bias draws of 0.002 rad/s and 0.02 m/s^2 per axis; the means' noise is 0.01/sqrt(400).
  EXPECT_LT(gyro_mean.norm(), 0.002 * 4 + 0.002);
  EXPECT_LT((force_sum / kSamples - expected_force).norm(), 0.02 * 4 + 0.002);
  const double spread = std::sqrt(gyro_square / kSamples / 3 - gyro_mean.squaredNorm() / 3);
  EXPECT_NEAR(spread, 0.01, 0.001);
}

TEST(SimulatedHand, TheSeedChangesTheNoiseAndNothingElse) {
  const auto run = [](std::uint64_t seed) {
    ComponentHarness harness(std::make_unique<SimulatedHand>());
    EXPECT_TRUE(harness.Start({.simulated = true, .seed = seed}).ok());
    for (int k = 0; k <= 100; ++k) {
      harness.Feed("setpoints", Pressures(7e4));
      EXPECT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
    }
    return std::pair{harness.Latest<msg::ImuSample>("imu_index_upper").angular_velocity().x(),
                     harness.Latest<msg::HandJointAngles>("joint_angles").rad()[5]};
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1).first, run(2).first);
  EXPECT_EQ(run(1).second, run(2).second);
}

// The blocked finger: the external torque holds the phalanx back during its window only.
TEST(SimulatedHand, ExternalTorqueActsDuringItsWindow) {
  ComponentHarness harness(std::make_unique<SimulatedHand>());
  ASSERT_TRUE(harness.Set("external_torque_dof", "middle_upper").ok());
  ASSERT_TRUE(harness.Set("external_torque_start", "1").ok());
  ASSERT_TRUE(harness.Set("external_torque_duration", "1").ok());
  ASSERT_TRUE(harness.Start({.simulated = true}).ok());
  const auto angle = [&] { return harness.Latest<msg::HandJointAngles>("joint_angles").rad()[7]; };
  double before = 0, during = 0;
  for (int k = 0; k <= 3000; ++k) {
    harness.Feed("setpoints", Pressures(1e5));
    ASSERT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
    if (k == 990) before = angle();
    if (k == 1990) during = angle();
  }
  // -0.02 N m over k(1 bar) = 0.04 N m/rad: 0.5 rad back, less what gravity adds as it drops.
  EXPECT_GT(before - during, 0.3);
  EXPECT_NEAR(angle(), before, 0.03);  // back within the hysteresis band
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
  ASSERT_TRUE(hand.Set("silent_sensor", "all").ok());
  ASSERT_TRUE(hand.Set("silent_start", "0.4").ok());
  ASSERT_TRUE(hand.Set("silent_duration", "0.2").ok());
  ASSERT_TRUE(hand.Set("stuck_sensor", "ring_lower").ok());
  ASSERT_TRUE(hand.Set("stuck_start", "0.1").ok());
  ASSERT_TRUE(hand.Set("stuck_duration", "0.5").ok());
  ASSERT_TRUE(hand.Start({.simulated = true}).ok());
  hand.Step(0);
  const std::uint64_t allocations = std_blocks::test::AllocationsInSteps(
      hand, 1000, kPeriod, kPeriod,
      [&](int k) { hand.Feed("setpoints", Pressures(1e5 + 5e4 * std::sin(0.01 * k))); });
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace plexus::hand
