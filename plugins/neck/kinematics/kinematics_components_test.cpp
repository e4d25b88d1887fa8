#include "neck/kinematics/kinematics_components.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "plexus/testing/captured_log.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::neck {
namespace {

using plexus::msg::Flag;
using plexus::msg::Scalar;
using plexus::std_blocks::test::Sample;
using plexus::testing::CapturedLog;
using plexus::testing::ComponentHarness;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::SizeIs;

constexpr TimeNs kPeriod = 10'000'000;  // 100 Hz

class KinematicsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(inverse_.Start().ok());
    ASSERT_TRUE(forward_.Start().ok());
  }
  // The target through inverse then forward, at step k.
  void Through(double inclination, double orientation, int k) {
    inverse_.Feed("inclination", Sample(inclination));
    inverse_.Feed("orientation", Sample(orientation));
    ASSERT_EQ(inverse_.Step(k * kPeriod), StepResult::kOk);
    for (const char* motor : {"motor1", "motor2", "motor3"}) {
      forward_.Feed(motor, inverse_.Latest<Scalar>(motor));
    }
    ASSERT_EQ(forward_.Step(k * kPeriod), StepResult::kOk);
  }
  double Motor(int i) { return inverse_.Latest<Scalar>("motor" + std::to_string(i)).value(); }

  ComponentHarness inverse_{std::make_unique<InverseKinematics>()};
  ComponentHarness forward_{std::make_unique<ForwardKinematics>()};
};

TEST_F(KinematicsTest, InverseThenForwardGivesTheTargetBack) {
  int k = 0;
  for (double inclination : {0.0, 5.0, 15.0, 25.0, 39.9}) {
    for (double orientation : {0.0, 45.0, 90.0, 200.0, 359.0}) {
      Through(inclination, orientation, k++);
      EXPECT_NEAR(forward_.Latest<Scalar>("inclination").value(), inclination, 1e-6);
      if (inclination > 0) {
        EXPECT_NEAR(
            std::remainder(forward_.Latest<Scalar>("orientation").value() - orientation, 360.0),
            0.0, 1e-6);
      }
      EXPECT_TRUE(inverse_.Latest<Flag>("in_workspace").value());
      EXPECT_TRUE(forward_.Latest<Flag>("in_workspace").value());
    }
  }
}

TEST_F(KinematicsTest, StraightNeckIsZeroOnEveryMotorBeforeAnyTarget) {
  ASSERT_EQ(inverse_.Step(0), StepResult::kOk);
  for (int i = 1; i <= 3; ++i) EXPECT_NEAR(Motor(i), 0.0, 1e-12);
}

TEST_F(KinematicsTest, InverseRefusesBeyondMaxInclinationHoldsAndLogsOnceASecond) {
  CapturedLog log;
  Through(20.0, 90.0, 0);
  const double held[3] = {Motor(1), Motor(2), Motor(3)};
  // 150 steps (1.5 s) asking for 45 deg: held, flagged, two lines (at 0.01 s and 1.01 s).
  for (int k = 1; k <= 150; ++k) {
    Through(45.0, 90.0, k);
    for (int i = 1; i <= 3; ++i) EXPECT_EQ(Motor(i), held[i - 1]);
    EXPECT_FALSE(inverse_.Latest<Flag>("in_workspace").value());
  }
  const std::vector<std::string> lines = log.Lines("under_test");
  ASSERT_THAT(lines, SizeIs(2));
  EXPECT_THAT(lines[0], HasSubstr("inclination 45.000 deg (orientation 90.000 deg) is beyond "
                                  "max_inclination 40 deg; holding the last valid motor targets "
                                  "(0 more refused steps"));
  EXPECT_THAT(lines[1], HasSubstr("(99 more refused steps since the last line)"));
  // Back inside: followed at once, flag up.
  Through(10.0, 90.0, 151);
  EXPECT_TRUE(inverse_.Latest<Flag>("in_workspace").value());
  EXPECT_NEAR(forward_.Latest<Scalar>("inclination").value(), 10.0, 1e-6);
}

TEST_F(KinematicsTest, InverseRefusesNegativeAndNonFiniteTargetsNamingThem) {
  CapturedLog log;
  Through(-5.0, 0.0, 0);
  EXPECT_FALSE(inverse_.Latest<Flag>("in_workspace").value());
  Through(std::nan(""), 0.0, 200);
  EXPECT_FALSE(inverse_.Latest<Flag>("in_workspace").value());
  for (int i = 1; i <= 3; ++i) EXPECT_EQ(Motor(i), 0.0);
  EXPECT_THAT(log.Lines("under_test"),
              Contains(HasSubstr("inclination -5 deg is negative (the range is 0 to "
                                 "max_inclination 40 deg")));
  EXPECT_THAT(log.Lines("under_test"), Contains(HasSubstr("not finite")));
}

TEST(KinematicsLimits, InverseRefusesACableBeyondItsLimit) {
  ComponentHarness inverse(std::make_unique<InverseKinematics>());
  ASSERT_TRUE(inverse.Set("min_cable_length", "0.09").ok());
  ASSERT_TRUE(inverse.Start().ok());
  CapturedLog log;
  // 20 deg toward cable 2 shortens it by about 0.04 m x 0.35 rad = 14 mm: below 0.09 m.
  inverse.Feed("inclination", Sample(20.0));
  inverse.Feed("orientation", Sample(120.0));
  ASSERT_EQ(inverse.Step(0), StepResult::kOk);
  EXPECT_FALSE(inverse.Latest<Flag>("in_workspace").value());
  EXPECT_THAT(log.Lines("under_test"), Contains(HasSubstr("cable 2 length 0.08")));
  EXPECT_THAT(log.Lines("under_test"), Contains(HasSubstr("is below min_cable_length 0.09 m")));
}

TEST(KinematicsLimits, ForwardRefusesMotorAnglesBeyondTheWorkspace) {
  ComponentHarness forward(std::make_unique<ForwardKinematics>());
  ASSERT_TRUE(forward.Start().ok());
  CapturedLog log;
  // 250 deg on motor 1: 4.4 cm of cable, beyond the 3.5 cm down to min_cable_length.
  forward.Feed("motor1", Sample(250.0));
  forward.Feed("motor2", Sample(-125.0));
  forward.Feed("motor3", Sample(-125.0));
  ASSERT_EQ(forward.Step(0), StepResult::kOk);
  EXPECT_FALSE(forward.Latest<Flag>("in_workspace").value());
  EXPECT_EQ(forward.Latest<Scalar>("inclination").value(), 0.0);
  EXPECT_THAT(log.Lines("under_test"), Contains(HasSubstr("cable 1 length 0.05637 m")));
}

TEST(KinematicsParameters, RefuseLimitsThatLeaveNoWorkspace) {
  ComponentHarness inverse(std::make_unique<InverseKinematics>());
  ASSERT_TRUE(inverse.Set("min_cable_length", "0.2").ok());
  EXPECT_THAT(inverse.Configure().message(),
              HasSubstr("min_cable_length (0.2) must be less than max_cable_length (0.135)"));
  ComponentHarness forward(std::make_unique<ForwardKinematics>());
  ASSERT_TRUE(forward.Set("max_cable_length", "0.09").ok());
  ASSERT_TRUE(forward.Set("min_cable_length", "0.08").ok());
  EXPECT_THAT(forward.Configure().message(),
              HasSubstr("must include the straight neck's cable length (0.1 m)"));
  ComponentHarness range(std::make_unique<InverseKinematics>());
  EXPECT_THAT(range.Set("max_inclination", "85").message(), HasSubstr("max_inclination"));
}

TEST_F(KinematicsTest, StepsAllocateNothing) {
  // The process's first log line sets up the log queue's thread state: not the step's doing.
  Through(45.0, 10.0, 0);
  Through(10.0, 10.0, 1);
  std::uint64_t allocations = 0;
  for (int k = 2; k < 1000; ++k) {
    inverse_.Feed("inclination", Sample(20.0 + 25.0 * std::sin(0.01 * k)));  // refused above 40
    inverse_.Feed("orientation", Sample(0.7 * k));
    {
      const plexus::testing::AllocationScope scope;
      inverse_.Step(k * kPeriod);
      allocations += scope.allocations();
    }
    for (const char* motor : {"motor1", "motor2", "motor3"}) {
      forward_.Feed(motor, inverse_.Latest<Scalar>(motor));
    }
    const plexus::testing::AllocationScope scope;
    forward_.Step(k * kPeriod);
    allocations += scope.allocations();
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace plexus::neck
