#include "std/fractional_pi/fractional_pi.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "plexus/testing/captured_log.h"
#include "std/common/test_util.h"
#include "std/first_order_plant/first_order_plant.h"
#include "std/fractional_pi/loop_analysis.h"

namespace plexus::std_blocks {
namespace {

using ::plexus::testing::ComponentHarness;
using test::kInfinity;
using test::Sample;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr TimeNs kPeriodNs = 10'000'000;

void SetAll(ComponentHarness& harness,
            std::initializer_list<std::pair<const char*, const char*>> parameters) {
  for (const auto& [name, value] : parameters) ASSERT_TRUE(harness.Set(name, value).ok()) << name;
}

TEST(FractionalPi, TopologyMatchesReadme) {
  ComponentHarness harness(std::make_unique<FractionalPi>());
  const Component& fopi = harness.component();
  test::ExpectPeriodic(fopi, 100.0);
  test::ExpectPorts(
      fopi, {{.name = "reference"},
             {.name = "measurement"},
             {.name = "feedforward", .required = false},
             {.name = "command", .direction = PortDirection::kOutput, .has_safe_value = true}});
  test::ExpectParameters(
      fopi,
      {{.name = "kp", .default_value = 1.0, .min = 0.0},
       {.name = "ki", .default_value = 0.0, .min = 0.0, .unit = "1/s^lambda"},
       {.name = "lambda", .default_value = 1.0, .min = 0.0, .max = 2.0},
       {.name = "discretisation",
        .type = ParameterType::kEnum,
        .default_value = std::string("grunwald_letnikov"),
        .choices = {"grunwald_letnikov", "oustaloup"}},
       {.name = "memory",
        .type = ParameterType::kInteger,
        .default_value = std::int64_t{400},
        .min = 1,
        .max = 1'000'000,
        .unit = "samples"},
       {.name = "oustaloup_low_frequency", .default_value = 0.01, .min = 0.0, .unit = "rad/s"},
       {.name = "oustaloup_high_frequency", .default_value = 100.0, .min = 0.0, .unit = "rad/s"},
       {.name = "oustaloup_order",
        .type = ParameterType::kInteger,
        .default_value = std::int64_t{3},
        .min = 0,
        .max = 50},
       {.name = "output_min", .default_value = -kInfinity},
       {.name = "output_max", .default_value = kInfinity},
       {.name = "anti_windup",
        .type = ParameterType::kEnum,
        .default_value = std::string("clamping"),
        .choices = {"clamping", "back_calculation", "none"}},
       {.name = "back_calculation_gain", .default_value = 1.0, .min = 0.0, .unit = "1/s"},
       {.name = "bumpless_start", .type = ParameterType::kBool, .default_value = true}});
}

// The soft neck's IMU loop (eq. 17 and 18) after a unit step, the controller at 100 Hz and
// std/FirstOrderPlant at 1 kHz: the error left after `seconds`.
double ErrorAfter(const char* discretisation, double seconds) {
  ComponentHarness plant(std::make_unique<FirstOrderPlant>());
  SetAll(plant, {{"gain", "0.65"}, {"time_constant", "0.156"}});
  EXPECT_TRUE(plant.Start().ok());
  ComponentHarness fopi(std::make_unique<FractionalPi>());
  SetAll(fopi, {{"kp", "0.2702503"},
                {"ki", "1.4920678"},
                {"lambda", "0.9"},
                {"discretisation", discretisation}});
  EXPECT_TRUE(fopi.Start().ok());
  fopi.Feed("reference", Sample(1.0));
  double y = 0.0;
  const TimeNs plant_period = 1'000'000;
  for (TimeNs t = 0; t <= SecondsToNs(seconds); t += plant_period) {
    EXPECT_EQ(plant.Step(t), StepResult::kOk);
    y = plant.Latest<msg::Scalar>("y").value();
    if (t % kPeriodNs == 0) {
      fopi.Feed("measurement", Sample(y));
      EXPECT_EQ(fopi.Step(t), StepResult::kOk);
      plant.Feed("u", fopi.Latest<msg::Scalar>("command"));
    }
  }
  return 1.0 - y;
}

TEST(FractionalPi, BehaviourClosedLoopHasNoSteadyStateError) {
  // The exact fractional loop approaches its reference only algebraically (its error falls like
  // t^-0.9): that error at 60 s is the bound. Grünwald-Letnikov's memory (4 s at 100 Hz) ends
  // the fractional tail early and then closes the error like an integer PI; Oustaloup's band
  // reaches down to 0.01 rad/s and follows the tail.
  const double exact_error = 1.0 - ClosedLoopStepResponse({0.2702503, 1.4920678, 0.9},
                                                          Plant::FirstOrder(0.65, 0.156), 60.0);
  EXPECT_GT(exact_error, 1e-3);
  EXPECT_LT(std::abs(ErrorAfter("grunwald_letnikov", 60.0)), 1e-4);
  EXPECT_LT(std::abs(ErrorAfter("oustaloup", 60.0)), exact_error);
}

TEST(FractionalPi, BehaviourFirstCommandIsTheFeedforward) {
  ComponentHarness harness(std::make_unique<FractionalPi>());
  SetAll(harness, {{"kp", "4"}, {"ki", "1"}, {"lambda", "0.5"}});
  ASSERT_TRUE(harness.Start().ok());
  harness.Feed("reference", Sample(2.0));
  harness.Feed("measurement", Sample(0.0));
  harness.Feed("feedforward", Sample(0.3));
  ASSERT_EQ(harness.Step(0), StepResult::kOk);
  EXPECT_NEAR(harness.Latest<msg::Scalar>("command").value(), 0.3, 1e-12);  // 8.3 - 8 rounded

  ComponentHarness kicked(std::make_unique<FractionalPi>());
  SetAll(kicked, {{"kp", "4"}, {"ki", "0"}, {"bumpless_start", "false"}});
  ASSERT_TRUE(kicked.Start().ok());
  kicked.Feed("reference", Sample(2.0));
  kicked.Feed("measurement", Sample(0.0));
  ASSERT_EQ(kicked.Step(0), StepResult::kOk);
  EXPECT_DOUBLE_EQ(kicked.Latest<msg::Scalar>("command").value(), 8.0);
}

TEST(FractionalPi, BehaviourWritesTheSafeCommandUntilBothInputsHaveASample) {
  ComponentHarness harness(std::make_unique<FractionalPi>());
  ASSERT_TRUE(harness.Start().ok());
  harness.Feed("reference", Sample(3.0));
  ASSERT_EQ(harness.Step(0), StepResult::kOk);
  EXPECT_EQ(harness.Latest<msg::Scalar>("command").value(), 0.0);
}

TEST(FractionalPi, ErrorMessagesRefuseAnOrderOutsideZeroToTwo) {
  for (const char* lambda : {"0", "2"}) {
    ComponentHarness harness(std::make_unique<FractionalPi>());
    ASSERT_TRUE(harness.Set("lambda", lambda).ok());
    EXPECT_THAT(
        harness.Configure().message(),
        HasSubstr(std::string("lambda must lie strictly between 0 and 2 (it is ") + lambda + ")"));
  }
  ComponentHarness harness(std::make_unique<FractionalPi>());
  EXPECT_THAT(harness.Set("lambda", "2.5").message(), HasSubstr("lambda"));
}

TEST(FractionalPi, ErrorMessagesRefuseABandThatIsEmptyOrAboveNyquist) {
  ComponentHarness empty(std::make_unique<FractionalPi>());
  SetAll(empty, {{"discretisation", "oustaloup"},
                 {"oustaloup_low_frequency", "10"},
                 {"oustaloup_high_frequency", "1"}});
  EXPECT_THAT(empty.Configure().message(),
              HasSubstr("oustaloup_low_frequency (10) must be less than "
                        "oustaloup_high_frequency (1)"));

  ComponentHarness fast(std::make_unique<FractionalPi>());
  SetAll(fast, {{"discretisation", "oustaloup"}, {"oustaloup_high_frequency", "400"}});
  ASSERT_TRUE(fast.Start().ok());
  fast.Feed("reference", Sample(1.0));
  fast.Feed("measurement", Sample(0.0));
  plexus::testing::CapturedLog log;
  EXPECT_EQ(fast.Step(0), StepResult::kError);
  EXPECT_THAT(log.Lines("under_test"),
              ElementsAre("ERROR under_test: oustaloup_high_frequency (400 rad/s) must be below "
                          "the Nyquist frequency pi * rate (314.159 rad/s at 100 Hz): lower it "
                          "or raise the rate"));
}

TEST(FractionalPi, ErrorMessagesRefuseLimitsAndBackCalculationLikeStdPid) {
  ComponentHarness limits(std::make_unique<FractionalPi>());
  SetAll(limits, {{"output_min", "1"}, {"output_max", "1"}});
  EXPECT_THAT(limits.Configure().message(),
              HasSubstr("output_min (1) must be less than output_max (1)"));
  ComponentHarness back(std::make_unique<FractionalPi>());
  SetAll(back, {{"anti_windup", "back_calculation"}, {"back_calculation_gain", "0"}});
  EXPECT_THAT(back.Configure().message(),
              HasSubstr("back_calculation_gain must be greater than 0 when anti_windup is "
                        "back_calculation (it is 0)"));
  EXPECT_THAT(back.Set("discretisation", "tustin").message(),
              HasSubstr("grunwald_letnikov, oustaloup"));
}

TEST(FractionalPi, ErrorMessagesFaultOnANonFiniteInput) {
  ComponentHarness harness(std::make_unique<FractionalPi>());
  ASSERT_TRUE(harness.Start().ok());
  harness.Feed("reference", Sample(1.0));
  harness.Feed("measurement", Sample(std::numeric_limits<double>::quiet_NaN()));
  plexus::testing::CapturedLog log;
  EXPECT_EQ(harness.Step(0), StepResult::kError);
  EXPECT_THAT(log.Lines("under_test"),
              ElementsAre("ERROR under_test: input is not finite: reference 1, measurement nan, "
                          "feedforward 0"));
}

TEST(FractionalPi, LifecycleActivationForgetsTheHistory) {
  ComponentHarness harness(std::make_unique<FractionalPi>());
  SetAll(harness, {{"kp", "0"}, {"ki", "1"}, {"lambda", "0.7"}, {"bumpless_start", "false"}});
  ASSERT_TRUE(harness.Start().ok());
  auto run = [&](TimeNs start) {
    for (int k = 0; k < 50; ++k) {
      harness.Feed("reference", Sample(1.0));
      harness.Feed("measurement", Sample(0.0));
      EXPECT_EQ(harness.Step(start + k * kPeriodNs), StepResult::kOk);
    }
    return harness.Latest<msg::Scalar>("command").value();
  };
  const double first = run(0);
  harness.Deactivate();
  ASSERT_TRUE(harness.Activate().ok());
  EXPECT_DOUBLE_EQ(run(50 * kPeriodNs), first);
}

TEST(FractionalPi, RealTimeStepsDoNotAllocate) {
  for (const char* discretisation : {"grunwald_letnikov", "oustaloup"}) {
    SCOPED_TRACE(discretisation);
    ComponentHarness harness(std::make_unique<FractionalPi>());
    SetAll(harness, {{"kp", "1.76"},
                     {"ki", "4.78"},
                     {"lambda", "0.8"},
                     {"output_min", "-1"},
                     {"output_max", "1"},
                     {"discretisation", discretisation}});
    ASSERT_TRUE(harness.Start().ok());
    const std::uint64_t allocations =
        test::AllocationsInSteps(harness, 10'000, 0, kPeriodNs, [&](int k) {
          harness.Feed("reference", Sample(k / 1000 % 2));  // a saturating square wave
          harness.Feed("measurement", Sample(0.001 * (k % 1000)));
          harness.Feed("feedforward", Sample(0.1));
        });
    EXPECT_EQ(allocations, 0u);
  }
}

}  // namespace
}  // namespace plexus::std_blocks
