// File: common/serial/driver_test_fixture.h
//
// The fixture of a board driver's tests against a simulated board (a PseudoTerminal, or a UDP
// peer): the driver in a ComponentHarness on the test's wall clock, each Step() stamped with the
// time since the fixture began as the host's wall-clock executor would, and stepped every 2 ms
// until a condition holds. Header-only; link plexus_common_serial_testing.
//
// Example:
//   class RigDriverTest : public serial::DriverTestFixture {
//    protected:
//     RigDriverTest() : DriverTestFixture(std::make_unique<RigDriver>(), {.timeout = 5s}) {}
//   };
//   TEST_F(RigDriverTest, Connects) {
//     SimulatedBoard board;
//     Start(board.slave_path());
//     ASSERT_TRUE(StepUntil([&] { return Health().connected(); }));
//   }
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "plexus/msg/diagnostics.h"
#include "plexus/testing/allocation_counter.h"
#include "plexus/testing/component_harness.h"

namespace plexus::serial {

struct DriverTestSetup {
  // The parameter that names the board (a serial device, a link address).
  std::string address_parameter = "device";
  // Set by Start() before the test's own: reconnecting quickly, for the tests of unplugging.
  std::vector<std::pair<std::string, std::string>> defaults = {{"reconnect_interval", "0.05"}};
  // How long StepUntil waits by default: generous, as the board and the driver share two busy
  // cores with other builds and tests.
  std::chrono::milliseconds timeout = std::chrono::seconds(10);
};

class DriverTestFixture : public ::testing::Test {
 public:
  using Clock = std::chrono::steady_clock;

 protected:
  explicit DriverTestFixture(std::unique_ptr<Component> driver, DriverTestSetup setup = {})
      : setup_(std::move(setup)), harness_(std::move(driver)) {}

  // Names the board, sets the setup's defaults and then `parameters`, and starts the driver.
  void Start(const std::string& address,
             std::initializer_list<std::pair<const char*, std::string>> parameters = {}) {
    ASSERT_TRUE(harness_.Set(setup_.address_parameter, address).ok());
    for (const auto& [name, value] : setup_.defaults) {
      ASSERT_TRUE(harness_.Set(name, value).ok()) << name;
    }
    for (const auto& [name, value] : parameters) {
      ASSERT_TRUE(harness_.Set(name, value).ok()) << name;
    }
    const Status status = harness_.Start();
    ASSERT_TRUE(status.ok()) << status.message();
  }
  StepResult Step() {
    return harness_.Step(
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - started_).count() + 1);
  }
  // Steps every 2 ms until `done` holds (true) or the timeout passes (false).
  bool StepUntil(const std::function<bool()>& done) { return StepUntil(done, setup_.timeout); }
  bool StepUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
    const Clock::time_point deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      EXPECT_EQ(Step(), StepResult::kOk);
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  }
  // The driver refuses a lockstep (--sim) run, saying `lockstep`, and `fresh`, another of its
  // kind, an empty address, saying `empty`: a board on the wall clock cannot be simulated time.
  void ExpectRefusesLockstepRunsAndAnEmptyAddress(std::unique_ptr<Component> fresh,
                                                  const std::string& lockstep,
                                                  const std::string& empty) {
    EXPECT_THAT(harness_.Configure({.simulated = true}).message(), ::testing::HasSubstr(lockstep));
    testing::ComponentHarness unnamed(std::move(fresh));
    ASSERT_TRUE(unnamed.Set(setup_.address_parameter, "").ok());
    EXPECT_THAT(unnamed.Configure().message(), ::testing::HasSubstr(empty));
  }
  // Steps `count` times, every 2 ms, each after before_step(k) (uncounted); returns what the
  // steps allocated, which a driver's Step() must keep at 0.
  std::uint64_t AllocationsInSteps(int count, const std::function<void(int)>& before_step = {}) {
    std::uint64_t allocations = 0;
    for (int k = 0; k < count; ++k) {
      if (before_step) before_step(k);
      testing::AllocationScope scope;
      const StepResult result = Step();
      allocations += scope.allocations();
      EXPECT_EQ(result, StepResult::kOk);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return allocations;
  }
  // None of the faults every link counts: garbage, a lost link, a board reset, a failed send.
  static void ExpectNoFaults(const msg::LinkHealth& health) {
    for (const auto& [name, count] : std::vector<std::pair<const char*, std::uint64_t>>{
             {"bad_checksum", health.bad_checksum()},
             {"malformed", health.malformed()},
             {"truncated", health.truncated()},
             {"bytes_discarded", health.bytes_discarded()},
             {"device_resets", health.device_resets()},
             {"disconnects", health.disconnects()},
             {"send_failures", health.send_failures()}}) {
      EXPECT_EQ(count, 0u) << name;
    }
  }
  msg::LinkHealth Health() { return harness_.Latest<msg::LinkHealth>("health"); }

  const DriverTestSetup setup_;
  const Clock::time_point started_ = Clock::now();
  testing::ComponentHarness harness_;
};

}  // namespace plexus::serial
