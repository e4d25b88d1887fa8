#include "hand/tracking_control/tracking_control.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "plexus/testing/captured_log.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::hand {
namespace {

using plexus::std_blocks::PidLaw;
using plexus::std_blocks::test::Sample;
using plexus::testing::ComponentHarness;
using ::testing::Contains;
using ::testing::HasSubstr;

constexpr TimeNs kPeriod = 10'000'000;  // 100 Hz
constexpr std::size_t kThumbUpper = 2;
static_assert(kDofs[kThumbUpper].name == "thumb_upper" && TrackingControl::FeedforwardOnly(2));
constexpr std::size_t kMiddleUpper = 7;
constexpr const char* kTwelve4e4 = "4e4, 4e4, 4e4, 4e4, 4e4, 4e4, 4e4, 4e4, 4e4, 4e4, 4e4, 4e4";
constexpr const char* kTwelveZeros = "0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0";

msg::HandJointAngles Angles(double rad) {
  msg::HandJointAngles angles;
  for (double& a : angles.rad()) a = rad;
  return angles;
}

class TrackingControlTest : public ::testing::Test {
 protected:
  void Start(std::initializer_list<std::pair<const char*, const char*>> parameters = {}) {
    ASSERT_TRUE(harness_.Set("feedforward_angles_thumb_upper", "0.1, 0.9, 1.5").ok());
    ASSERT_TRUE(harness_.Set("feedforward_pressures_thumb_upper", "0, 5e4, 1e5").ok());
    ASSERT_TRUE(harness_.Set("feedforward_angles_middle_upper", "0.1, 0.9, 1.5").ok());
    ASSERT_TRUE(harness_.Set("feedforward_pressures_middle_upper", "0, 5e4, 1e5").ok());
    for (const auto& [name, value] : parameters)
      ASSERT_TRUE(harness_.Set(name, value).ok()) << name;
    ASSERT_TRUE(harness_.Start().ok());
  }
  const msg::ChamberPressures& StepAt(int k) {
    EXPECT_EQ(harness_.Step(k * kPeriod), StepResult::kOk) << "step " << k;
    return harness_.Latest<msg::ChamberPressures>("setpoints");
  }

  ComponentHarness harness_{std::make_unique<TrackingControl>()};
};

TEST_F(TrackingControlTest, DeclaresAReferencePerDofNamedByTheLayout) {
  const Component& control = harness_.component();
  std_blocks::test::ExpectPeriodic(control, 100.0);
  for (const Dof& dof : kDofs) {
    const std::string name(dof.name);
    EXPECT_NE(control.FindPort("reference_" + name), nullptr) << name;
    EXPECT_TRUE(harness_.Set("feedforward_angles_" + name, "0.1, 0.2").ok()) << name;
    EXPECT_TRUE(harness_.Set("feedforward_pressures_" + name, "0, 1e4").ok()) << name;
  }
  EXPECT_NE(control.FindPort("reference"), nullptr);
  EXPECT_NE(control.FindPort("estimate"), nullptr);
  EXPECT_NE(control.FindPort("setpoints"), nullptr);
}

TEST_F(TrackingControlTest, EachChannelIsPidLawWithTheFeedforward) {
  Start({{"kp", "1e4, 1e4, 1e4, 1e4, 1e4, 1e4, 1e4, 3e4, 1e4, 1e4, 1e4, 1e4"}});
  PidLaw law({.limits = {.min = 0.0, .max = 2e5}, .derivative_filter_time_constant = 0.01});
  for (int k = 0; k < 50; ++k) {
    const double reference = 0.5 + 0.2 * std::sin(0.1 * k), estimate = 0.4 + 0.01 * k;
    msg::HandJointAngles estimates = Angles(estimate);
    harness_.Feed("reference", Angles(reference));
    harness_.Feed("estimate", estimates);
    // The table's interpolation, as PiecewiseLinear computes it (reference within [0.1, 0.9]).
    const double feedforward = (reference - 0.1) / (0.9 - 0.1) * 5e4;
    const double expected =
        law.Step(reference, estimate, 0.01, {.kp = 3e4, .ki = 1e5, .kd = 1e3}, feedforward);
    EXPECT_DOUBLE_EQ(StepAt(k).gauge_pa()[kMiddleUpper], expected) << "step " << k;
  }
}

TEST_F(TrackingControlTest, TheUpperThumbRunsOnFeedforwardAlone) {
  Start();
  harness_.Feed("reference", Angles(0.9));
  for (int k = 0; k < 20; ++k) {
    harness_.Feed("estimate", Angles(k % 2 == 0 ? 0.0 : 1.5));
    EXPECT_DOUBLE_EQ(StepAt(k).gauge_pa()[kThumbUpper], 5e4);
  }
  // Nor is its (absent) estimate read: an estimator's NaN for it is no fault.
  msg::HandJointAngles estimates = Angles(0.9);
  estimates.rad()[kThumbUpper] = std::numeric_limits<double>::quiet_NaN();
  harness_.Feed("estimate", estimates);
  EXPECT_DOUBLE_EQ(StepAt(20).gauge_pa()[kThumbUpper], 5e4);
}

TEST_F(TrackingControlTest, WithoutAnEstimateFeedforwardWithoutAReferenceVented) {
  Start({{"pressure_min", "1000"}});
  harness_.Feed("reference_middle_upper", Sample(0.5));
  const msg::ChamberPressures& out = StepAt(0);
  EXPECT_DOUBLE_EQ(out.gauge_pa()[kMiddleUpper], 2.5e4);
  EXPECT_DOUBLE_EQ(out.gauge_pa()[0], 1000.0);
  EXPECT_DOUBLE_EQ(out.gauge_pa()[kThumbUpper], 1000.0);
}

TEST_F(TrackingControlTest, ADofsScalarOverridesItsChannel) {
  Start();
  harness_.Feed("reference", Angles(0.1));
  harness_.Feed("reference_middle_upper", Sample(1.5));
  EXPECT_DOUBLE_EQ(StepAt(0).gauge_pa()[kMiddleUpper], 1e5);
}

// A finger blocked 0.5 rad short of its reference for 2 s, then let go onto it.
double CommandAfterRelease(ComponentHarness& harness) {
  harness.Feed("reference", Angles(0.9));
  for (int k = 0; k < 200; ++k) {
    harness.Feed("estimate", Angles(0.4));
    EXPECT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
  }
  EXPECT_DOUBLE_EQ(harness.Latest<msg::ChamberPressures>("setpoints").gauge_pa()[kMiddleUpper],
                   1e5);
  harness.Feed("estimate", Angles(0.9));
  EXPECT_EQ(harness.Step(200 * kPeriod), StepResult::kOk);
  return harness.Latest<msg::ChamberPressures>("setpoints").gauge_pa()[kMiddleUpper];
}

TEST_F(TrackingControlTest, ClampingStopsTheIntegralAtTheLimit) {
  Start({{"pressure_max", "1e5"}, {"kp", kTwelve4e4}, {"kd", kTwelveZeros}});
  // Frozen where the output reached the limit: I = p_max - p_ff - kp e, so at e = 0 the command
  // is p_max - kp 0.5 = 8e4 Pa, give or take the last step's increment (ki e dt = 500 Pa).
  EXPECT_NEAR(CommandAfterRelease(harness_), 8e4, 500);
}

TEST_F(TrackingControlTest, WithoutAntiWindupTheIntegralWindsUp) {
  Start(
      {{"pressure_max", "1e5"}, {"anti_windup", "none"}, {"kp", kTwelve4e4}, {"kd", kTwelveZeros}});
  // I = ki e t = 1e5 0.5 2 = 1e5 Pa, p_ff + I = 1.5e5: still saturated after the release.
  EXPECT_DOUBLE_EQ(CommandAfterRelease(harness_), 1e5);
}

TEST_F(TrackingControlTest, RefusesWhatItCannotRun) {
  ComponentHarness no_thumb(std::make_unique<TrackingControl>());
  EXPECT_THAT(no_thumb.component().CheckParameters().message(),
              HasSubstr("feedforward_angles_thumb_upper is empty: this DOF carries no sensor"));
  ComponentHarness limits(std::make_unique<TrackingControl>());
  ASSERT_TRUE(limits.Set("feedforward_angles_thumb_upper", "0.1, 0.9").ok());
  ASSERT_TRUE(limits.Set("feedforward_pressures_thumb_upper", "0, 5e4").ok());
  ASSERT_TRUE(limits.Set("pressure_min", "3e5").ok());
  EXPECT_THAT(limits.component().CheckParameters().message(),
              HasSubstr("pressure_min (3e+05) must be less than pressure_max (2e+05)"));
  ASSERT_TRUE(limits.Set("pressure_min", "0").ok());
  ASSERT_TRUE(limits.Set("feedforward_pressures_thumb_upper", "0, 5e4, 1e5").ok());
  EXPECT_THAT(limits.component().CheckParameters().message(),
              HasSubstr("feedforward_angles_thumb_upper has 2 values but "
                        "feedforward_pressures_thumb_upper has 3"));
}

TEST_F(TrackingControlTest, ADofNotMeasuredHoldsItsSetpointAndLawTheOthersGoOn) {
  Start();
  harness_.Feed("reference", Angles(0.9));
  PidLaw law({.limits = {.min = 0.0, .max = 2e5}, .derivative_filter_time_constant = 0.01});
  const PidLaw::Gains gains{.kp = 1e4, .ki = 1e5, .kd = 1e3};
  double held = 0.0;
  for (int k = 0; k < 20; ++k) {
    harness_.Feed("estimate", Angles(0.4));
    held = StepAt(k).gauge_pa()[kMiddleUpper];
    EXPECT_DOUBLE_EQ(held, law.Step(0.9, 0.4, 0.01, gains, 5e4)) << "step " << k;
  }
  // Five instants without the middle phalanx's estimate: its setpoint stays, the index's moves.
  msg::HandJointAngles estimates = Angles(0.4);
  estimates.rad()[kMiddleUpper] = std::numeric_limits<double>::quiet_NaN();
  const double index_before = harness_.Latest<msg::ChamberPressures>("setpoints").gauge_pa()[4];
  for (int k = 20; k < 25; ++k) {
    harness_.Feed("estimate", estimates);
    const msg::ChamberPressures& out = StepAt(k);
    EXPECT_DOUBLE_EQ(out.gauge_pa()[kMiddleUpper], held) << "step " << k;
    EXPECT_GT(out.gauge_pa()[4], index_before) << "step " << k;  // its integral still grows
  }
  const auto& control = harness_.component<TrackingControl>();
  EXPECT_EQ(control.unmeasured_steps(kMiddleUpper), 5u);
  EXPECT_EQ(control.unmeasured_steps(4), 0u);
  // Measured again: the law goes on from where it was held (one step's dt, no integral of
  // the gap).
  harness_.Feed("estimate", Angles(0.4));
  EXPECT_DOUBLE_EQ(StepAt(25).gauge_pa()[kMiddleUpper], law.Step(0.9, 0.4, 0.01, gains, 5e4));
}

TEST_F(TrackingControlTest, ADofNotMeasuredLongerThanMaxUnmeasuredFaultsNamingIt) {
  Start({{"max_unmeasured_s", "0.05"}});
  plexus::testing::CapturedLog log;
  harness_.Feed("reference", Angles(0.5));
  msg::HandJointAngles estimates = Angles(0.5);
  estimates.rad()[kMiddleUpper] = std::numeric_limits<double>::quiet_NaN();
  harness_.Feed("estimate", estimates);
  for (int k = 0; k <= 5; ++k) StepAt(k);  // 0.05 s: still held
  EXPECT_EQ(harness_.Step(6 * kPeriod), StepResult::kError);
  EXPECT_THAT(log.Lines("under_test"),
              Contains(HasSubstr("estimate of middle_upper has been NaN (not measured) for 0.06 "
                                 "s, more than max_unmeasured_s 0.05 s")));
}

TEST_F(TrackingControlTest, AnInfiniteEstimateFaultsNamingTheDof) {
  Start();
  plexus::testing::CapturedLog log;
  harness_.Feed("reference", Angles(0.5));
  msg::HandJointAngles estimates = Angles(0.5);
  estimates.rad()[kMiddleUpper] = std::numeric_limits<double>::infinity();
  harness_.Feed("estimate", estimates);
  EXPECT_EQ(harness_.Step(0), StepResult::kError);
  EXPECT_THAT(log.Lines("under_test"), Contains(HasSubstr("estimate of middle_upper is inf rad")));
}

msg::Flag Safe(bool value) {
  msg::Flag flag;
  flag.value(value);
  return flag;
}

TEST_F(TrackingControlTest, SafeVentsEveryChannelWhileTrueAndRestartsAfresh) {
  Start({{"pressure_min", "1000"}});
  harness_.Feed("reference", Angles(0.9));
  for (int k = 0; k < 100; ++k) {
    harness_.Feed("estimate", Angles(0.4));  // 0.5 rad short: the integral grows
    StepAt(k);
  }
  harness_.Feed("safe", Safe(true));
  for (int k = 100; k < 110; ++k) {
    harness_.Feed("estimate", Angles(0.4));
    const msg::ChamberPressures& out = StepAt(k);
    for (double u : out.gauge_pa()) EXPECT_DOUBLE_EQ(u, 1000.0) << "step " << k;
  }
  // Cleared: each channel's law as a new one, its integral empty (the table gives 5e4 at 0.9).
  harness_.Feed("safe", Safe(false));
  harness_.Feed("estimate", Angles(0.4));
  PidLaw law({.limits = {.min = 1000.0, .max = 2e5}, .derivative_filter_time_constant = 0.01});
  EXPECT_DOUBLE_EQ(StepAt(110).gauge_pa()[kMiddleUpper],
                   law.Step(0.9, 0.4, 0.01, {.kp = 1e4, .ki = 1e5, .kd = 1e3}, 5e4));
}

TEST_F(TrackingControlTest, WhileSafeANonFiniteEstimateIsNotRead) {
  Start();
  harness_.Feed("reference", Angles(0.5));
  harness_.Feed("estimate", Angles(std::numeric_limits<double>::quiet_NaN()));
  harness_.Feed("safe", Safe(true));
  EXPECT_EQ(harness_.Step(0), StepResult::kOk);
}

TEST_F(TrackingControlTest, StepsAllocateNothing) {
  Start();
  harness_.Step(0);
  const std::uint64_t allocations =
      std_blocks::test::AllocationsInSteps(harness_, 1000, kPeriod, kPeriod, [&](int k) {
        harness_.Feed("reference", Angles(0.5 + 0.3 * std::sin(0.01 * k)));
        harness_.Feed("reference_middle_upper", Sample(0.8));
        harness_.Feed("estimate", Angles(0.5));
        harness_.Feed("safe", Safe(k % 100 < 10));
      });
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace plexus::hand
