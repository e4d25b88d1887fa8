// Tests of hand/Bno055Uart against the simulated chip on a pseudo-terminal (PtyBno055), on the
// wall clock: samples and the fusion quaternion reach the ports, a chip that power-cycles is
// started again and counted, silence makes the outputs stale, and Step() allocates nothing.
#include "hand/bno055/bno055_uart_component.h"

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <thread>

#include "hand/bno055/bno055_uart_device.h"
#include "plexus/testing/allocation_counter.h"
#include "plexus/testing/component_harness.h"

namespace plexus::hand {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

class Bno055UartTest : public ::testing::Test {
 protected:
  void Start(std::initializer_list<std::pair<const char*, std::string>> parameters = {}) {
    ASSERT_TRUE(harness_.Set("device", chip_.slave_path()).ok());
    ASSERT_TRUE(harness_.Set("reconnect_interval", "0.05").ok());
    for (const auto& [name, value] : parameters) ASSERT_TRUE(harness_.Set(name, value).ok());
    const Status status = harness_.Start();
    ASSERT_TRUE(status.ok()) << status.message();
  }
  StepResult Step() {
    return harness_.Step(
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - started_).count() + 1);
  }
  bool StepUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout = 10s) {
    const Clock::time_point deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      EXPECT_EQ(Step(), StepResult::kOk);
      if (done()) return true;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  msg::LinkHealth Health() { return harness_.Latest<msg::LinkHealth>("health"); }

  bno055::PtyBno055 chip_;
  const Clock::time_point started_ = Clock::now();
  testing::ComponentHarness harness_{std::make_unique<Bno055Uart>()};
};

TEST_F(Bno055UartTest, PublishesSamplesAndTheFusionQuaternion) {
  Start();
  ASSERT_TRUE(StepUntil([&] { return harness_.Written("fusion") >= 30; }));
  const auto imu = harness_.Latest<msg::ImuSample>("imu");
  EXPECT_NEAR(imu.specific_force().z(), bno055::kStandardGravity, 0.3);
  EXPECT_LE(imu.calibration().gyroscope(), 3);
  const auto fusion = harness_.Latest<msg::OrientationEstimate>("fusion");
  // Level: the quaternion's x and y are small (its heading waits for the magnetometer).
  EXPECT_NEAR(fusion.orientation().x(), 0.0, 0.05);
  EXPECT_NEAR(fusion.orientation().y(), 0.0, 0.05);
  EXPECT_TRUE(std::isnan(fusion.covariance()[0]));
  EXPECT_TRUE(Health().connected());
  EXPECT_FALSE(Health().stale());
  EXPECT_GT(Health().frames_ok(), 30u);
  EXPECT_EQ(chip_.mode(), bno055::OperatingMode::kNdof);
}

TEST_F(Bno055UartTest, AmgPublishesNoFusionAndNoCalibrationStatus) {
  Start({{"mode", "amg"}});
  ASSERT_TRUE(StepUntil([&] { return harness_.Written("imu") >= 10; }));
  EXPECT_EQ(harness_.Written("fusion"), 0u);
  EXPECT_EQ(harness_.Latest<msg::ImuSample>("imu").calibration().gyroscope(), 255);
}

TEST_F(Bno055UartTest, AChipThatPowerCyclesIsStartedAgain) {
  Start();
  ASSERT_TRUE(StepUntil([&] { return harness_.Written("imu") >= 10; }));
  chip_.PowerCycle();
  ASSERT_TRUE(StepUntil([&] { return Health().device_resets() >= 1; }));
  EXPECT_GE(Health().stale_events(), 1u);  // deaf while it booted
  const std::uint64_t before = harness_.Written("imu");
  ASSERT_TRUE(StepUntil([&] {
    return harness_.Written("imu") >= before + 10 && chip_.mode() == bno055::OperatingMode::kNdof;
  }));
  EXPECT_FALSE(Health().stale());
}

TEST_F(Bno055UartTest, SilenceMakesTheOutputsStale) {
  Start();
  ASSERT_TRUE(StepUntil([&] { return harness_.Written("imu") >= 10; }));
  chip_.set_silent(true);
  ASSERT_TRUE(StepUntil([&] { return Health().stale(); }));
  EXPECT_EQ(Health().stale_events(), 1u);
  chip_.set_silent(false);
  ASSERT_TRUE(StepUntil([&] { return !Health().stale(); }));
}

TEST_F(Bno055UartTest, StepsWithoutAllocating) {
  Start();
  ASSERT_TRUE(StepUntil([&] { return harness_.Written("imu") >= 5; }));
  testing::AllocationScope scope;
  for (int i = 0; i < 50; ++i) {
    Step();
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

TEST(Bno055UartConfigure, RefusesAnEmptyDevice) {
  testing::ComponentHarness harness(std::make_unique<Bno055Uart>());
  ASSERT_TRUE(harness.Set("device", "").ok());
  EXPECT_NE(harness.Start().message().find("parameter device is empty"), std::string::npos);
}

}  // namespace
}  // namespace plexus::hand
