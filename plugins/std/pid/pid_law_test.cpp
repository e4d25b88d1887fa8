#include "std/pid/pid_law.h"

#include <gtest/gtest.h>

namespace plexus::std_blocks {
namespace {

using AntiWindup = PidLaw::AntiWindup;
using DerivativeOn = PidLaw::DerivativeOn;
using Gains = PidLaw::Gains;

TEST(PidLawTest, ProportionalTermIsKpTimesError) {
  PidLaw pid;
  EXPECT_DOUBLE_EQ(pid.Step(1.0, 0.25, 0.01, {.kp = 2.0}), 1.5);
  EXPECT_DOUBLE_EQ(pid.terms().proportional, 1.5);
  EXPECT_DOUBLE_EQ(pid.Step(-1.0, 1.0, 0.01, {.kp = 2.0}), -4.0);
}

TEST(PidLawTest, IntegralIsTheSumOfErrorTimesMeasuredInterval) {
  // Eq. (2): Ki sum_i e[i] dt_i, the current sample included (backward Euler).
  PidLaw pid;
  const Gains gains{.ki = 0.5};
  const double errors[] = {2.0, 1.0, -3.0, 0.5};
  const double intervals[] = {0.01, 0.03, 0.005, 0.1};
  double sum = 0.0;
  for (int n = 0; n < 4; ++n) {
    sum += errors[n] * intervals[n];
    EXPECT_DOUBLE_EQ(pid.Step(errors[n], 0.0, intervals[n], gains), 0.5 * sum) << "step " << n;
  }
  EXPECT_DOUBLE_EQ(pid.state().integral, 0.5 * (0.02 + 0.03 - 0.015 + 0.05));
}

TEST(PidLawTest, DerivativeIsTheBackwardDifferenceOverTheMeasuredInterval) {
  PidLaw pid({.derivative_on = DerivativeOn::kError});
  const Gains gains{.kd = 0.2};
  EXPECT_DOUBLE_EQ(pid.Step(0.0, 0.0, 0.01, gains), 0.0);  // nothing to difference against yet
  EXPECT_DOUBLE_EQ(pid.Step(0.3, 0.0, 0.01, gains), 0.2 * 0.3 / 0.01);
  EXPECT_DOUBLE_EQ(pid.Step(0.1, 0.0, 0.04, gains), 0.2 * -0.2 / 0.04);
}

TEST(PidLawTest, FirstStepHasNoDerivative) {
  PidLaw pid({.derivative_on = DerivativeOn::kError});
  EXPECT_DOUBLE_EQ(pid.Step(5.0, 0.0, 0.01, {.kd = 1.0}), 0.0);
}

TEST(PidLawTest, DerivativeFilterIsFirstOrderLowPassByBackwardEuler) {
  // d_n = (Tf d_{n-1} + x_n - x_{n-1}) / (Tf + dt): a unit step of x, Tf = 0.03, dt = 0.01.
  PidLaw pid({.derivative_on = DerivativeOn::kError, .derivative_filter_time_constant = 0.03});
  const Gains gains{.kd = 1.0};
  pid.Step(0.0, 0.0, 0.01, gains);
  EXPECT_DOUBLE_EQ(pid.Step(1.0, 0.0, 0.01, gains), 1.0 / 0.04);
  EXPECT_DOUBLE_EQ(pid.Step(1.0, 0.0, 0.01, gains), 0.03 * 25.0 / 0.04);
  EXPECT_DOUBLE_EQ(pid.Step(1.0, 0.0, 0.02, gains), 0.03 * 18.75 / 0.05);
}

TEST(PidLawTest, DerivativeOnMeasurementHasNoKickOnReferenceSteps) {
  PidLaw on_error({.derivative_on = DerivativeOn::kError});
  PidLaw on_measurement({.derivative_on = DerivativeOn::kMeasurement});
  const Gains gains{.kd = 0.1};
  on_error.Step(0.0, 0.0, 0.01, gains);
  on_measurement.Step(0.0, 0.0, 0.01, gains);
  EXPECT_DOUBLE_EQ(on_error.Step(1.0, 0.0, 0.01, gains), 10.0);
  EXPECT_DOUBLE_EQ(on_measurement.Step(1.0, 0.0, 0.01, gains), 0.0);
  // Both oppose a change of the measurement alike.
  EXPECT_DOUBLE_EQ(on_error.Step(1.0, 0.5, 0.01, gains), -5.0);
  EXPECT_DOUBLE_EQ(on_measurement.Step(1.0, 0.5, 0.01, gains), -5.0);
}

TEST(PidLawTest, CommandIsClampedToTheLimits) {
  PidLaw pid({.limits = {.min = -1.0, .max = 2.0}, .anti_windup = AntiWindup::kNone});
  EXPECT_EQ(pid.Step(1.0, 0.0, 0.01, {.kp = 10.0}), 2.0);
  EXPECT_DOUBLE_EQ(pid.terms().unsaturated, 10.0);
  EXPECT_EQ(pid.Step(-1.0, 0.0, 0.01, {.kp = 10.0}), -1.0);
  EXPECT_DOUBLE_EQ(pid.Step(0.1, 0.0, 0.01, {.kp = 10.0}), 1.0);
}

TEST(PidLawTest, FeedforwardIsAddedBeforeSaturation) {
  PidLaw pid({.limits = {.min = -1.0, .max = 1.0}});
  EXPECT_DOUBLE_EQ(pid.Step(0.2, 0.0, 0.01, {.kp = 1.0}, 0.5), 0.7);
  EXPECT_DOUBLE_EQ(pid.terms().feedforward, 0.5);
  EXPECT_EQ(pid.Step(0.2, 0.0, 0.01, {.kp = 1.0}, 0.9), 1.0);
}

TEST(PidLawTest, ClampingHoldsTheIntegratorWhileSaturatedAndReleasesItOnTheWayBack) {
  PidLaw pid({.limits = {.min = -1.0, .max = 1.0}, .anti_windup = AntiWindup::kClamping});
  const Gains gains{.ki = 10.0};
  for (int n = 0; n < 100; ++n) {
    const double command = pid.Step(1.0, 0.0, 0.01, gains);
    EXPECT_EQ(command, pid.terms().unsaturated) << "saturated at step " << n;
  }
  // Ten steps of 0.1 reach the limit; the ninety after them add nothing.
  EXPECT_DOUBLE_EQ(pid.state().integral, 1.0);
  // An error of the other sign integrates at once.
  EXPECT_DOUBLE_EQ(pid.Step(-1.0, 0.0, 0.01, gains), 0.9);
}

TEST(PidLawTest, ClampingHoldsTheIntegratorAtTheLowerLimitToo) {
  // The mirror image of the test above: the excess below output_min is negative, and so is an
  // increment that drives the output further down.
  PidLaw pid({.limits = {.min = -1.0, .max = 1.0}, .anti_windup = AntiWindup::kClamping});
  const Gains gains{.ki = 10.0};
  for (int n = 0; n < 100; ++n) {
    const double command = pid.Step(-1.0, 0.0, 0.01, gains);
    EXPECT_EQ(command, pid.terms().unsaturated) << "saturated at step " << n;
    EXPECT_GE(command, -1.0) << "step " << n;
  }
  // Ten steps of -0.1 reach the limit; the ninety after them subtract nothing.
  EXPECT_DOUBLE_EQ(pid.state().integral, -1.0);
  // An error of the other sign integrates at once: -1 + 10 * 1 * 0.01.
  EXPECT_DOUBLE_EQ(pid.Step(1.0, 0.0, 0.01, gains), -0.9);
}

TEST(PidLawTest, BackCalculationPullsTheIntegratorBackUpToTheLowerLimit) {
  // kt = 10/s, dt = 0.1 s, ki = 1, error -20: I_c = I_{n-1} - 2 and
  // I_n = I_c - (v_c - min) / 2 with v_c = I_c, min = -1:
  //   step 1: I_c = -2,   I_1 = -2 - (-2 + 1) / 2 = -1.5
  //   step 2: I_c = -3.5, I_2 = -3.5 - (-3.5 + 1) / 2 = -2.25
  // and at equilibrium ki e = kt (v - min): I = min + ki e / kt = -1 - 20 / 10 = -3.
  PidLaw pid({.limits = {.min = -1.0, .max = 1.0},
              .anti_windup = AntiWindup::kBackCalculation,
              .back_calculation_gain = 10.0});
  const Gains gains{.ki = 1.0};
  EXPECT_EQ(pid.Step(-20.0, 0.0, 0.1, gains), -1.0);
  EXPECT_DOUBLE_EQ(pid.state().integral, -1.5);
  EXPECT_EQ(pid.Step(-20.0, 0.0, 0.1, gains), -1.0);
  EXPECT_DOUBLE_EQ(pid.state().integral, -2.25);
  for (int n = 0; n < 100; ++n) pid.Step(-20.0, 0.0, 0.1, gains);
  EXPECT_NEAR(pid.state().integral, -3.0, 1e-12);
}

TEST(PidLawTest, NoAntiWindupLetsTheIntegratorGrowPastTheLimit) {
  PidLaw pid({.limits = {.min = -1.0, .max = 1.0}, .anti_windup = AntiWindup::kNone});
  for (int n = 0; n < 100; ++n) EXPECT_LE(pid.Step(1.0, 0.0, 0.01, {.ki = 10.0}), 1.0);
  EXPECT_NEAR(pid.state().integral, 10.0, 1e-12);
}

TEST(PidLawTest, BackCalculationIsTheImplicitEulerStepOfTheTrackingLaw) {
  // kt = 10/s, dt = 0.1 s: I_n = I_c - kt dt / (1 + kt dt) (v_c - max) = I_c - (v_c - 1) / 2.
  PidLaw pid({.limits = {.min = -1.0, .max = 1.0},
              .anti_windup = AntiWindup::kBackCalculation,
              .back_calculation_gain = 10.0});
  const Gains gains{.ki = 1.0};
  EXPECT_EQ(pid.Step(20.0, 0.0, 0.1, gains), 1.0);
  EXPECT_DOUBLE_EQ(pid.state().integral, 2.0 - 0.5 * (2.0 - 1.0));
  EXPECT_EQ(pid.Step(20.0, 0.0, 0.1, gains), 1.0);
  EXPECT_DOUBLE_EQ(pid.state().integral, 3.5 - 0.5 * (3.5 - 1.0));
  // At equilibrium ki e = kt (v - max): the integrator settles at max + ki e / kt = 3.
  for (int n = 0; n < 100; ++n) pid.Step(20.0, 0.0, 0.1, gains);
  EXPECT_NEAR(pid.state().integral, 3.0, 1e-12);
}

TEST(PidLawTest, BackCalculationWithinTheLimitsIsPlainIntegration) {
  PidLaw pid({.limits = {.min = -1.0, .max = 1.0},
              .anti_windup = AntiWindup::kBackCalculation,
              .back_calculation_gain = 10.0});
  EXPECT_DOUBLE_EQ(pid.Step(2.0, 0.0, 0.1, {.ki = 1.0}), 0.2);
}

TEST(PidLawTest, GainsChangingBetweenStepsLeaveTheIntegralContinuous) {
  // A gain schedule K(reference) switches ki; what was integrated stays as it was.
  PidLaw pid;
  for (int n = 0; n < 10; ++n) pid.Step(1.0, 0.0, 0.1, {.ki = 1.0});
  EXPECT_DOUBLE_EQ(pid.state().integral, 1.0);
  EXPECT_DOUBLE_EQ(pid.Step(1.0, 0.0, 0.1, {.ki = 3.0}), 1.3);
}

TEST(PidLawTest, ResetForgetsIntegralAndDerivativeHistory) {
  PidLaw pid({.derivative_on = DerivativeOn::kError});
  const Gains gains{.ki = 1.0, .kd = 1.0};
  pid.Step(1.0, 0.0, 0.1, gains);
  pid.Step(2.0, 0.0, 0.1, gains);
  pid.Reset();
  EXPECT_EQ(pid.state().integral, 0.0);
  EXPECT_FALSE(pid.state().has_previous);
  EXPECT_DOUBLE_EQ(pid.Step(2.0, 0.0, 0.1, gains), 0.2);  // no derivative, one step of integral
}

}  // namespace
}  // namespace plexus::std_blocks
