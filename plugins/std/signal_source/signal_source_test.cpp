#include "std/signal_source/signal_source.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "std/common/test_util.h"

namespace plexus::std_blocks {
namespace {

using ::plexus::testing::ComponentHarness;
using ::testing::HasSubstr;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

class SignalSourceTest : public ::testing::Test {
 protected:
  // Sets `parameters` (name, value pairs) and starts the component.
  void Start(std::initializer_list<std::pair<const char*, const char*>> parameters) {
    for (const auto& [name, value] : parameters)
      ASSERT_TRUE(harness_.Set(name, value).ok()) << name;
    ASSERT_TRUE(harness_.Start().ok());
  }
  double At(double t) {
    EXPECT_EQ(harness_.Step(SecondsToNs(t)), StepResult::kOk);
    return harness_.Latest<msg::Scalar>("y").value();
  }

  ComponentHarness harness_{std::make_unique<SignalSource>()};
};

TEST_F(SignalSourceTest, TopologyMatchesReadme) {
  const Component& source = harness_.component();
  test::ExpectPeriodic(source, 100.0);
  test::ExpectPorts(source, {{.name = "y", .direction = PortDirection::kOutput}});
  test::ExpectParameters(
      source, {{.name = "waveform",
                .type = ParameterType::kEnum,
                .default_value = std::string("step"),
                .choices = {"step", "ramp", "sine", "square", "chirp"}},
               {.name = "amplitude", .default_value = 1.0},
               {.name = "offset", .default_value = 0.0},
               {.name = "frequency", .default_value = 1.0, .min = 0.0, .unit = "Hz"},
               {.name = "phase", .default_value = 0.0, .unit = "rad"},
               {.name = "start_time", .default_value = 0.0, .min = 0.0, .unit = "s"},
               {.name = "chirp_end_frequency", .default_value = 10.0, .min = 0.0, .unit = "Hz"},
               {.name = "chirp_duration", .default_value = 10.0, .min = 1e-9, .unit = "s"},
               {.name = "ramp_duration", .default_value = 1.0, .min = 1e-9, .unit = "s"}});
}

TEST_F(SignalSourceTest, BehaviourStepSwitchesAtStartTime) {
  Start({{"offset", "0.5"}, {"amplitude", "2"}, {"start_time", "0.05"}});
  for (int k = 0; k < 5; ++k) EXPECT_EQ(At(k * 0.01), 0.5) << "step " << k;
  EXPECT_EQ(At(0.05), 2.5);
  EXPECT_EQ(At(3.0), 2.5);
}

// Fig. 14 of the soft-neck paper: 0 to 10 deg in 10 s, here from 2 s on top of an offset of 1.
TEST_F(SignalSourceTest, BehaviourRampRisesLinearlyFromStartTimeOverItsDurationThenHolds) {
  Start({{"waveform", "ramp"},
         {"offset", "1"},
         {"amplitude", "10"},
         {"start_time", "2"},
         {"ramp_duration", "10"}});
  EXPECT_EQ(At(0.0), 1.0);
  EXPECT_EQ(At(2.0), 1.0);  // the rise starts at start_time: continuous there
  for (int k = 1; k < 1000; ++k) {
    const double t = 2.0 + k * 0.01;
    EXPECT_NEAR(At(t), 1.0 + (t - 2.0), 1e-12) << "t = " << t;  // slope amplitude / duration
  }
  EXPECT_EQ(At(12.0), 11.0);  // continuous at the end, then held
  EXPECT_EQ(At(50.0), 11.0);
}

TEST_F(SignalSourceTest, BehaviourRampFallsForANegativeAmplitude) {
  Start({{"waveform", "ramp"}, {"amplitude", "-4"}, {"ramp_duration", "2"}});
  EXPECT_EQ(At(0.0), 0.0);
  EXPECT_NEAR(At(0.5), -1.0, 1e-12);
  EXPECT_EQ(At(2.5), -4.0);
}

TEST_F(SignalSourceTest, BehaviourSineHasAmplitudeOffsetFrequencyAndPhase) {
  Start({{"waveform", "sine"},
         {"amplitude", "3"},
         {"offset", "1"},
         {"frequency", "2"},
         {"phase", "0.3"}});
  for (int k = 0; k < 200; ++k) {
    const double t = k * 0.01;
    EXPECT_NEAR(At(t), 1.0 + 3.0 * std::sin(kTwoPi * 2.0 * t + 0.3), 1e-12) << "t = " << t;
  }
}

TEST_F(SignalSourceTest, BehaviourSquareIsHighInTheFirstHalfOfEachCycle) {
  Start({{"waveform", "square"},
         {"amplitude", "2"},
         {"offset", "1"},
         {"frequency", "1"},
         {"phase", "1.5707963267948966"}});  // a quarter cycle ahead
  EXPECT_EQ(At(0.0), 3.0);
  EXPECT_EQ(At(0.2), 3.0);
  EXPECT_EQ(At(0.3), -1.0);
  EXPECT_EQ(At(0.7), -1.0);
  EXPECT_EQ(At(0.8), 3.0);
  EXPECT_EQ(At(1.2), 3.0);
}

TEST_F(SignalSourceTest, BehaviourChirpFollowsTheLinearChirpPhaseIntegral) {
  constexpr double kF0 = 1.0, kF1 = 4.0, kDuration = 2.0;
  Start({{"waveform", "chirp"},
         {"frequency", "1"},
         {"chirp_end_frequency", "4"},
         {"chirp_duration", "2"},
         {"phase", "1.5707963267948966"}});
  // Phase 2 pi (f0 t + (f1 - f0) t^2 / (2 T)) up to T: (f0 + f1) T / 2 = 5 cycles, so the cosine
  // (phase pi/2) crosses zero ten times; then f1 from where the sweep ended.
  int zero_crossings = 0;
  double previous = At(0.0);
  for (int k = 1; k <= 3000; ++k) {
    const double t = k * 0.001;
    const double cycles = t <= kDuration ? kF0 * t + (kF1 - kF0) * t * t / (2.0 * kDuration)
                                         : (kF0 + kF1) * kDuration / 2.0 + kF1 * (t - kDuration);
    const double y = At(t);
    EXPECT_NEAR(y, std::cos(kTwoPi * cycles), 1e-9) << "t = " << t;
    if (t <= kDuration && (y > 0) != (previous > 0)) ++zero_crossings;
    previous = y;
  }
  EXPECT_EQ(zero_crossings, 10);
}

TEST_F(SignalSourceTest, BehaviourTimeCountsFromTheFirstStepAfterActivation) {
  Start({{"waveform", "sine"}, {"frequency", "2"}});
  EXPECT_NEAR(At(7.0), 0.0, 1e-12);
  EXPECT_NEAR(At(7.125), 1.0, 1e-12);  // a quarter cycle after the first step
  harness_.Deactivate();
  ASSERT_TRUE(harness_.Activate().ok());
  EXPECT_NEAR(At(9.0), 0.0, 1e-12);
}

TEST_F(SignalSourceTest, LifecycleReconfiguresAfterCleanup) {
  EXPECT_EQ(harness_.State(), LifecycleState::kUnconfigured);
  ASSERT_TRUE(harness_.Configure().ok());
  EXPECT_EQ(harness_.State(), LifecycleState::kInactive);
  ASSERT_TRUE(harness_.Activate().ok());
  EXPECT_EQ(harness_.State(), LifecycleState::kActive);
  EXPECT_EQ(At(0.0), 1.0);  // default: unit step at 0
  harness_.Deactivate();
  EXPECT_EQ(harness_.State(), LifecycleState::kInactive);
  harness_.Cleanup();
  EXPECT_EQ(harness_.State(), LifecycleState::kUnconfigured);
  Start({{"waveform", "square"}, {"amplitude", "4"}});
  EXPECT_EQ(At(5.0), 4.0);
  EXPECT_EQ(At(5.6), -4.0);
}

TEST_F(SignalSourceTest, ErrorMessagesNameTheParameterAndTheValidChoicesOrRange) {
  const Status waveform = harness_.Set("waveform", "triangle");
  ASSERT_FALSE(waveform.ok());
  EXPECT_THAT(waveform.message(), HasSubstr("waveform"));
  for (const char* choice : {"step", "ramp", "sine", "square", "chirp"}) {
    EXPECT_THAT(waveform.message(), HasSubstr(choice));
  }
  const Status frequency = harness_.Set("frequency", "-1");
  ASSERT_FALSE(frequency.ok());
  EXPECT_THAT(frequency.message(), HasSubstr("frequency"));
  const Status duration = harness_.Set("chirp_duration", "0");
  ASSERT_FALSE(duration.ok());
  EXPECT_THAT(duration.message(), HasSubstr("chirp_duration"));
  const Status ramp = harness_.Set("ramp_duration", "0");
  ASSERT_FALSE(ramp.ok());
  EXPECT_THAT(ramp.message(), HasSubstr("ramp_duration"));
}

TEST_F(SignalSourceTest, RealTimeStepsDoNotAllocate) {
  for (const char* waveform : {"step", "ramp", "sine", "square", "chirp"}) {
    SCOPED_TRACE(waveform);
    ComponentHarness harness(std::make_unique<SignalSource>());
    ASSERT_TRUE(harness.Set("waveform", waveform).ok());
    ASSERT_TRUE(harness.Start().ok());
    EXPECT_EQ(test::AllocationsInSteps(harness, 10'000, 0, 10'000'000, [](int) {}), 0u);
  }
}

}  // namespace
}  // namespace plexus::std_blocks
