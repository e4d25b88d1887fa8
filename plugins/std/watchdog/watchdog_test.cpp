#include "std/watchdog/watchdog.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "plexus/msg/canopen.h"
#include "plexus/testing/captured_log.h"
#include "std/common/test_util.h"

namespace plexus::std_blocks {
namespace {

using ::plexus::testing::ComponentHarness;
using ::testing::Contains;
using ::testing::HasSubstr;

constexpr TimeNs kPeriod = 10'000'000;  // 100 Hz

msg::Flag FlagOf(bool value) {
  msg::Flag flag;
  flag.value(value);
  return flag;
}

class WatchdogTest : public ::testing::Test {
 protected:
  // An IMU topic that must keep coming and a drive's fault topic, as in the neck's graphs.
  void Start(std::initializer_list<std::pair<const char*, const char*>> parameters = {}) {
    for (const auto& [name, value] : parameters)
      ASSERT_TRUE(harness_.Set(name, value).ok()) << name;
    harness_.BindAny<msg::Scalar>("alive", "imu/inclination");
    harness_.BindAny<msg::Cia402Fault>("trip", "drive2/faults");
    ASSERT_TRUE(harness_.Start().ok());
  }
  // One step at k periods, after the IMU sample of that time when `imu` is true.
  bool StepAt(int k, bool imu = true) {
    harness_.SetTime(k * kPeriod);
    if (imu) harness_.Feed("imu/inclination", test::Sample(1.0));
    EXPECT_EQ(harness_.Step(k * kPeriod), StepResult::kOk);
    return harness_.Latest<msg::Flag>("tripped").value();
  }
  void Reset(int k, bool value) {
    harness_.SetTime(k * kPeriod);
    harness_.Feed("reset", FlagOf(value));
  }

  ComponentHarness harness_{std::make_unique<Watchdog>(), "interlock"};
};

TEST_F(WatchdogTest, TopologyMatchesReadme) {
  const Component& watchdog = harness_.component();
  test::ExpectPeriodic(watchdog, Watchdog::kDefaultRateHz);
  test::ExpectPorts(watchdog,
                    {{.name = "alive", .type = "", .required = false, .direct_feedthrough = false},
                     {.name = "trip", .type = "", .required = false, .direct_feedthrough = false},
                     {.name = "reset", .type = "plexus::msg::Flag", .required = false},
                     {.name = "tripped",
                      .direction = PortDirection::kOutput,
                      .type = "plexus::msg::Flag",
                      .has_safe_value = true}});
  test::ExpectParameters(
      watchdog, {{.name = "timeout", .default_value = 0.1, .min = 1e-6, .unit = "s"},
                 {.name = "startup_grace", .default_value = 0.0, .min = 0.0, .unit = "s"}});
}

TEST_F(WatchdogTest, ASilentAliveTopicTripsOnceItsTimeoutHasPassedAndNamesIt) {
  Start({{"timeout", "0.05"}});
  for (int k = 0; k < 20; ++k) ASSERT_FALSE(StepAt(k)) << "step " << k;
  plexus::testing::CapturedLog log;
  // The last sample came at step 19: 50 ms later (step 24) is still within the timeout.
  for (int k = 20; k <= 24; ++k) ASSERT_FALSE(StepAt(k, /*imu=*/false)) << "step " << k;
  EXPECT_TRUE(StepAt(25, /*imu=*/false));
  EXPECT_THAT(log.Lines("interlock"),
              Contains(HasSubstr("tripped: imu/inclination (input alive) silent for 0.060 s, "
                                 "timeout 0.050 s")));
  // Latched: the topic coming back does not clear it.
  EXPECT_TRUE(StepAt(26));
  EXPECT_TRUE(StepAt(27));
}

TEST_F(WatchdogTest, ATopicNeverHeardFromHasTheGraceAndTheTimeoutFromTheFirstStep) {
  Start({{"timeout", "0.05"}, {"startup_grace", "0.1"}});
  for (int k = 0; k <= 15; ++k) ASSERT_FALSE(StepAt(k, /*imu=*/false)) << "step " << k;
  EXPECT_TRUE(StepAt(16, /*imu=*/false));
}

TEST_F(WatchdogTest, AnySampleOnATripTopicTripsAndNamesIt) {
  Start();
  for (int k = 0; k < 5; ++k) ASSERT_FALSE(StepAt(k));
  plexus::testing::CapturedLog log;
  msg::Cia402Fault fault;
  fault.node(2);
  harness_.SetTime(5 * kPeriod);
  harness_.Feed("drive2/faults", fault);
  EXPECT_TRUE(StepAt(5));
  EXPECT_THAT(log.Lines("interlock"),
              Contains(HasSubstr("tripped: a sample on drive2/faults (input trip)")));
}

TEST_F(WatchdogTest, AResetClearsOnlyOnARisingEdgeWithEveryAliveTopicFresh) {
  Start({{"timeout", "0.05"}});
  for (int k = 0; k < 3; ++k) StepAt(k);
  int k = 3;
  while (!StepAt(k, /*imu=*/false)) ++k;
  plexus::testing::CapturedLog log;
  Reset(++k, true);
  EXPECT_TRUE(StepAt(k, /*imu=*/false));  // still silent: refused
  EXPECT_THAT(log.Lines("interlock"),
              Contains(HasSubstr("reset refused: imu/inclination (input alive) is still silent")));
  EXPECT_TRUE(StepAt(++k));  // fresh, but the reset input is still true: no new edge
  Reset(++k, false);
  EXPECT_TRUE(StepAt(k));
  Reset(++k, true);
  EXPECT_FALSE(StepAt(k));
}

TEST(Watchdog, NothingToWatchIsRefusedAtConfigure) {
  ComponentHarness harness(std::make_unique<Watchdog>(), "interlock");
  const Status started = harness.Start();
  ASSERT_FALSE(started.ok());
  EXPECT_THAT(started.message(), HasSubstr("no topic to watch: bind at least one topic to input "
                                           "\"alive\""));
}

TEST_F(WatchdogTest, StepAllocatesNothingWhileWatchingTrippingAndResetting) {
  Start({{"timeout", "0.05"}});
  // The process' first log line sets up the log service once (a host has done so before any
  // step): a trip before counting, then a fresh activation.
  for (int k = 0; k < 10; ++k) StepAt(k, /*imu=*/false);
  harness_.Deactivate();
  ASSERT_TRUE(harness_.Activate().ok());
  msg::Cia402Fault fault;
  const TimeNs first = 10 * kPeriod;
  const std::uint64_t allocations =
      test::AllocationsInSteps(harness_, 2'000, first, kPeriod, [&](int k) {
        harness_.SetTime(first + k * kPeriod);
        const int phase = k % 500;  // silent from 400 to 449: a trip, then a reset at 470
        if (phase < 400 || phase >= 450) harness_.Feed("imu/inclination", test::Sample(1.0));
        if (phase == 460) harness_.Feed("reset", FlagOf(false));
        if (phase == 470) harness_.Feed("reset", FlagOf(true));
        if (k == 1'234) harness_.Feed("drive2/faults", fault);
      });
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace plexus::std_blocks
