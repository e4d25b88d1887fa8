#include "hand/valve_terminal/valve_terminal.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include "hand/valve_terminal/simulated_valve_terminal.h"
#include "plexus/testing/allocation_counter.h"
#include "plexus/testing/component_harness.h"

namespace plexus::hand {
namespace {

using namespace std::chrono_literals;
using plexus::msg::ChamberPressures;
using plexus::msg::LinkHealth;
using plexus::msg::ValveTerminalState;
using plexus::testing::ComponentHarness;
using valve::SimulatedValveTerminal;
using Clock = std::chrono::steady_clock;
using ::testing::HasSubstr;

// Generous: the terminal and the driver share two busy cores with other builds and tests.
constexpr auto kTimeout = 10s;

double Highest(const std::array<double, valve::kChannels>& p) {
  return *std::max_element(p.begin(), p.end());
}

// The component and the simulated terminal on real loopback UDP sockets, on the wall clock.
class ValveTerminalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(terminal_.Start().ok());
    ASSERT_TRUE(harness_.Set("address", "127.0.0.1").ok());
    ASSERT_TRUE(harness_.Set("port", std::to_string(terminal_.port())).ok());
    ASSERT_TRUE(harness_.Set("local_address", "127.0.0.1").ok());
    ASSERT_TRUE(harness_.Set("local_port", "0").ok());
    const Status status = harness_.Start();
    ASSERT_TRUE(status.ok()) << status.message();
  }
  void TearDown() override { harness_.Deactivate(); }
  StepResult Step() {
    return harness_.Step(
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - started_).count() + 1);
  }
  void FeedSetpoint(double gauge_pa) {
    ChamberPressures setpoint;
    std::fill(setpoint.gauge_pa().begin(), setpoint.gauge_pa().end(), gauge_pa);
    harness_.Feed("setpoints", setpoint);
  }
  // Steps every 2 ms (feeding `setpoint` unless negative) until `done` holds or the timeout.
  bool StepUntil(const std::function<bool()>& done, double setpoint = -1.0) {
    const Clock::time_point deadline = Clock::now() + kTimeout;
    while (Clock::now() < deadline) {
      if (setpoint >= 0.0) FeedSetpoint(setpoint);
      EXPECT_EQ(Step(), StepResult::kOk);
      if (done()) return true;
      std::this_thread::sleep_for(2ms);
    }
    return false;
  }
  LinkHealth Health() { return harness_.Latest<LinkHealth>("health"); }
  double Measured(std::size_t i) {
    return harness_.Latest<ChamberPressures>("measured").gauge_pa()[i];
  }
  bool Regulating() {
    return harness_.Written("measured") > 0 && std::abs(Measured(0) - 1.0e5) < 2.0e3 &&
           std::abs(Measured(11) - 1.0e5) < 2.0e3;
  }

  const Clock::time_point started_ = Clock::now();
  SimulatedValveTerminal terminal_{{}};
  ComponentHarness harness_{std::make_unique<ValveTerminal>()};
};

// hand_valve_sim --setpoint-log's hook: each SETPOINT taken, once, with its seq and pressures,
// stamped on the steady clock after it arrived; a CONFIG, or a SETPOINT refused, is not one.
TEST(SimulatedValveTerminalHook, ReportsEachSetpointTakenWithItsArrivalTime) {
  std::mutex mutex;
  std::vector<std::tuple<std::int64_t, std::uint32_t, valve::Setpoint>> taken;
  SimulatedValveTerminal::Settings settings;
  settings.on_setpoint = [&](std::int64_t received_ns, std::uint32_t seq,
                             const valve::Setpoint& setpoint) {
    const std::lock_guard lock(mutex);
    taken.emplace_back(received_ns, seq, setpoint);
  };
  SimulatedValveTerminal terminal(settings);
  ASSERT_TRUE(terminal.Start().ok());
  net::UdpSocket host;
  ASSERT_TRUE(host.Open("127.0.0.1", 0).ok());
  sockaddr_in to{};
  ASSERT_TRUE(net::UdpSocket::Resolve("127.0.0.1", terminal.port(), to).ok());
  valve::Setpoint setpoint{.mode = valve::Mode::kPressure};
  setpoint.pressure_pa.fill(2.0e5F);
  setpoint.pressure_pa[9] = 1.5e5F;
  const auto sent_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
        .count();
  };
  const std::int64_t before = sent_ns();
  ASSERT_TRUE(host.SendTo(valve::Encode({.seq = 1, .message = valve::Config{}}), to));
  ASSERT_TRUE(host.SendTo(valve::Encode({.seq = 2, .message = setpoint}), to));
  ASSERT_TRUE(host.SendTo(valve::Encode({.seq = 2, .message = setpoint}), to));  // not after 2
  setpoint.pressure_pa[9] = 1.6e5F;
  ASSERT_TRUE(host.SendTo(valve::Encode({.seq = 3, .message = setpoint}), to));
  const Clock::time_point deadline = Clock::now() + 2s;
  while (Clock::now() < deadline && terminal.counters().setpoints < 2) {
    std::this_thread::sleep_for(1ms);
  }
  terminal.Stop();
  const std::lock_guard lock(mutex);
  ASSERT_EQ(taken.size(), 2u);
  EXPECT_EQ(std::get<1>(taken[0]), 2u);
  EXPECT_EQ(std::get<2>(taken[0]).pressure_pa[9], 1.5e5F);
  EXPECT_EQ(std::get<1>(taken[1]), 3u);
  EXPECT_EQ(std::get<2>(taken[1]).pressure_pa[9], 1.6e5F);
  EXPECT_GE(std::get<0>(taken[0]), before);
  EXPECT_LE(std::get<0>(taken[0]), std::get<0>(taken[1]));
  EXPECT_LE(std::get<0>(taken[1]), sent_ns());
}

TEST(ValveTerminalChecks, RefusesLockstepRunsAndABadAddress) {
  ComponentHarness harness(std::make_unique<ValveTerminal>());
  EXPECT_THAT(harness.Configure({.simulated = true}).message(),
              HasSubstr("which a lockstep (--sim) run cannot wait for; run hand_valve_sim"));
  ComponentHarness bad(std::make_unique<ValveTerminal>());
  ASSERT_TRUE(bad.Set("address", "hand.local").ok());
  EXPECT_THAT(bad.Configure().message(),
              HasSubstr("parameter address: \"hand.local\" is not an IPv4 address"));
}

TEST_F(ValveTerminalTest, RegulatesTheSetpointsOverLoopbackUdp) {
  ASSERT_TRUE(StepUntil([&] { return Regulating(); }, 1.0e5));
  const auto state = harness_.Latest<ValveTerminalState>("state");
  EXPECT_TRUE(state.config_acknowledged());
  EXPECT_FALSE(state.terminal_safe());
  EXPECT_FALSE(state.host_safe());
  EXPECT_NEAR(state.active_gauge_pa()[5], 1.0e5, 1.0);
  EXPECT_NEAR(state.supply_gauge_pa(), 4.0e5, 1.0);
  EXPECT_FALSE(Health().stale());
  EXPECT_GT(Health().frames_ok(), 0u);
  EXPECT_EQ(Health().malformed(), 0u);
}

// The graph stops feeding setpoints: the host sends SAFE at its watchdog and the terminal vents.
TEST_F(ValveTerminalTest, ASilentHostVentsToASafePressure) {
  ASSERT_TRUE(StepUntil([&] { return Regulating(); }, 1.0e5));
  const Clock::time_point silent_from = Clock::now();
  ASSERT_TRUE(StepUntil([&] { return Highest(terminal_.pressures_gauge_pa()) < 5.0e3; }));
  const double vented_s = std::chrono::duration<double>(Clock::now() - silent_from).count();
  // The host watchdog (0.1 s), a send period, venting 1 bar to 5 kPa (25 ms ramp + 90 ms tail).
  const PressureLoopParameters loop;
  const double bound_s =
      0.1 + 0.005 + 1.0e5 / loop.max_rate_pa_s + loop.time_constant_s * std::log(1.0e5 / 5.0e3);
  // The wall clock's time is reported, not asserted (a loaded machine delays both ends' threads):
  // TerminalModelTest and HostSessionTest pin the deadlines on an injected clock.
  std::printf("silent host: vented below 5 kPa in %.1f ms (deadline %.1f ms)\n", vented_s * 1e3,
              bound_s * 1e3);
  EXPECT_EQ(terminal_.mode(), valve::Mode::kSafe);
  ASSERT_TRUE(StepUntil([&] { return harness_.Latest<ValveTerminalState>("state").host_safe(); }));
  EXPECT_EQ(harness_.Latest<ValveTerminalState>("state").host_watchdog_trips(), 1u);
}

// The terminal stops hearing and answering: it vents by its own watchdog, the host goes stale.
TEST_F(ValveTerminalTest, ASilentTerminalVentsByItsWatchdogAndTheHostGoesStale) {
  ASSERT_TRUE(StepUntil([&] { return Regulating(); }, 1.0e5));
  terminal_.Inject(SimulatedValveTerminal::Fault::kSilent);
  const Clock::time_point silent_from = Clock::now();
  const std::uint64_t written = harness_.Written("measured");
  const auto since = [&] {
    return std::chrono::duration<double>(Clock::now() - silent_from).count();
  };
  double stale_s = -1.0, vented_s = -1.0;
  ASSERT_TRUE(StepUntil(
      [&] {
        if (stale_s < 0 && Health().stale()) stale_s = since();
        if (vented_s < 0 && Highest(terminal_.pressures_gauge_pa()) < 5.0e3) vented_s = since();
        return stale_s >= 0 && vented_s >= 0;
      },
      1.0e5));
  const PressureLoopParameters loop;
  const double bound_s =
      0.1 + 0.005 + 1.0e5 / loop.max_rate_pa_s + loop.time_constant_s * std::log(1.0e5 / 5.0e3);
  std::printf(
      "silent terminal: host stale after %.1f ms; terminal vented in %.1f ms (deadline %.1f "
      "ms)\n",
      stale_s * 1e3, vented_s * 1e3, bound_s * 1e3);  // reported, not asserted (as above)
  EXPECT_EQ(terminal_.counters().watchdog_trips, 1u);
  EXPECT_EQ(Health().stale_events(), 1u);
  const std::uint64_t stale_written = harness_.Written("measured");
  for (int k = 0; k < 20; ++k) {
    FeedSetpoint(1.0e5);
    Step();
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(harness_.Written("measured"), stale_written);  // nothing while stale
  EXPECT_GT(stale_written, written - 1);
  terminal_.Inject(SimulatedValveTerminal::Fault::kNone);
  ASSERT_TRUE(StepUntil([&] { return !Health().stale() && Regulating(); }, 1.0e5));
}

TEST_F(ValveTerminalTest, EveryInjectedFaultIsCountedAndNoneCrashes) {
  ASSERT_TRUE(StepUntil([&] { return Regulating(); }, 1.0e5));
  const auto state = [&] { return harness_.Latest<ValveTerminalState>("state"); };
  terminal_.Inject(SimulatedValveTerminal::Fault::kGarbage);
  ASSERT_TRUE(StepUntil([&] { return Health().malformed() + Health().truncated() >= 10; }, 1.0e5));
  terminal_.Inject(SimulatedValveTerminal::Fault::kBadVersion);
  const std::uint64_t malformed = Health().malformed();
  ASSERT_TRUE(StepUntil([&] { return Health().malformed() >= malformed + 10; }, 1.0e5));
  terminal_.Inject(SimulatedValveTerminal::Fault::kDuplicate);
  ASSERT_TRUE(StepUntil([&] { return state().stale_dropped() >= 10; }, 1.0e5));
  terminal_.Inject(SimulatedValveTerminal::Fault::kReorder);
  const std::uint64_t dropped = state().stale_dropped();
  ASSERT_TRUE(StepUntil([&] { return state().stale_dropped() >= dropped + 10; }, 1.0e5));
  terminal_.Inject(SimulatedValveTerminal::Fault::kNone);
  ASSERT_TRUE(StepUntil([&] { return Regulating() && !Health().stale(); }, 1.0e5));
  EXPECT_GT(state().bad_version(), 0u);
  EXPECT_GT(Health().bytes_discarded(), 0u);
}

// Deactivate's last SETPOINT is SAFE: the terminal vents at once, not at its watchdog.
TEST_F(ValveTerminalTest, DeactivateVentsTheTerminalAtOnce) {
  ASSERT_TRUE(StepUntil([&] { return Regulating(); }, 1.0e5));
  harness_.Deactivate();
  const Clock::time_point deadline = Clock::now() + kTimeout;
  while (terminal_.mode() != valve::Mode::kSafe && Clock::now() < deadline) {
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_EQ(terminal_.mode(), valve::Mode::kSafe);
  EXPECT_EQ(terminal_.counters().watchdog_trips, 0u);
}

TEST_F(ValveTerminalTest, StepsAllocateNothing) {
  ASSERT_TRUE(StepUntil([&] { return Regulating(); }, 1.0e5));
  std::uint64_t allocations = 0;
  const std::uint64_t before = harness_.Written("measured");
  for (int k = 0; k < 300; ++k) {
    FeedSetpoint(1.0e5);
    const plexus::testing::AllocationScope scope;
    const StepResult result = Step();
    allocations += scope.allocations();
    ASSERT_EQ(result, StepResult::kOk);
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(harness_.Written("measured"), before + 100);  // the steps had STATEs to publish
}

}  // namespace
}  // namespace plexus::hand
