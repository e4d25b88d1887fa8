#include "hand/valve_terminal/terminal_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace plexus::hand::valve {
namespace {

using ::testing::HasSubstr;
constexpr std::int64_t kMs = 1000000;
constexpr double kAtm = kStandardAtmospherePa;

std::string SetpointBytes(std::uint32_t seq, Mode mode, float gauge_pa) {
  Setpoint setpoint{.mode = mode};
  setpoint.pressure_pa.fill(static_cast<float>(gauge_pa + kAtm));
  return Encode({.seq = seq, .message = setpoint});
}
double Highest(const std::array<double, kChannels>& p) {
  return *std::max_element(p.begin(), p.end());
}

// The terminal on an injected clock, a SETPOINT and a STATE every 5 ms.
class TerminalModelTest : public ::testing::Test {
 protected:
  void Run(std::int64_t until_ns, float gauge_pa, bool host_sends = true) {
    for (; now_ns_ < until_ns; now_ns_ += 5 * kMs) {
      if (host_sends) {
        EXPECT_EQ(model_.Receive(SetpointBytes(++seq_, Mode::kPressure, gauge_pa), now_ns_), "");
      }
      last_ = std::get<State>(model_.Advance(now_ns_).message);
    }
  }
  TerminalModel model_{{}};
  std::int64_t now_ns_ = 0;
  std::uint32_t seq_ = 0;
  State last_;
};

TEST_F(TerminalModelTest, RegulatesToTheSetpointAndReportsItMeasured) {
  Run(500 * kMs, 1.0e5F);
  EXPECT_EQ(last_.mode, Mode::kPressure);
  EXPECT_EQ(last_.seq_echo, seq_);
  for (std::size_t i = 0; i < kChannels; ++i) {
    EXPECT_NEAR(model_.pressures_gauge_pa()[i], 1.0e5, 1.0);
    EXPECT_NEAR(last_.measured_pa[i] - kAtm, 1.0e5, 1000.0);  // noise and one LSB
  }
}

TEST_F(TerminalModelTest, ClampsToTheConfigAndSaysSo) {
  Run(500 * kMs, 5.0e5F);  // above the default 2 bar p_max
  EXPECT_NE(last_.status & kStatusClamped, 0);
  EXPECT_FLOAT_EQ(last_.active_pa[0], static_cast<float>(kAtm + 2.0e5));
  EXPECT_NEAR(model_.pressures_gauge_pa()[0], 2.0e5, 1.0);
}

TEST_F(TerminalModelTest, SlewLimitsTheActiveSetpoint) {
  Config config = TerminalModel::DefaultConfig(kAtm);
  config.slew_pa_per_s.fill(1.0e6F);  // 10 bar/s
  ASSERT_EQ(model_.Receive(Encode({.seq = 1, .message = config}), 0), "");
  Run(50 * kMs, 1.5e5F);
  EXPECT_NE(last_.status & kStatusSlewLimited, 0);
  EXPECT_NEAR(last_.active_pa[0] - kAtm, 1.0e6 * 0.045, 100.0);  // nine 5 ms steps after the first
  EXPECT_EQ(last_.config_seq, 1u);
}

TEST_F(TerminalModelTest, RefusesAConfigAboveTheSupplyAndMalformedDatagrams) {
  Config config = TerminalModel::DefaultConfig(kAtm);
  config.max_pa[4] = static_cast<float>(kAtm + 4.0e5);  // the supply itself
  EXPECT_THAT(model_.Receive(Encode({.seq = 1, .message = config}), 0),
              HasSubstr("p_max[4] 501325 Pa is above the supply 501325 Pa less 0.1 bar"));
  EXPECT_NE(std::get<State>(model_.Advance(0).message).status & kStatusConfigRejected, 0);
  EXPECT_THAT(model_.Receive("garbage, not a datagram", 0), HasSubstr("byte 0 (magic)"));
  EXPECT_EQ(model_.counters().refused, 2u);
}

TEST_F(TerminalModelTest, DropsReorderedAndDuplicatedSetpoints) {
  EXPECT_EQ(model_.Receive(SetpointBytes(5, Mode::kPressure, 1.0e5F), 0), "");
  EXPECT_THAT(model_.Receive(SetpointBytes(5, Mode::kPressure, 0.0F), 0), HasSubstr("not after 5"));
  EXPECT_THAT(model_.Receive(SetpointBytes(4, Mode::kSafe, 0.0F), 0), HasSubstr("not after 5"));
  EXPECT_EQ(model_.counters().stale_dropped, 2u);
  EXPECT_EQ(model_.mode(), Mode::kPressure);
}

TEST_F(TerminalModelTest, BootsSafeAndTripsOnASetpointTakenBeforeItsFirstCycle) {
  EXPECT_EQ(std::get<State>(model_.Advance(0).message).mode, Mode::kSafe);
  TerminalModel fresh({});
  ASSERT_EQ(fresh.Receive(SetpointBytes(1, Mode::kPressure, 1.0e5F), 0), "");
  EXPECT_EQ(std::get<State>(fresh.Advance(99 * kMs).message).mode, Mode::kPressure);
  const State tripped = std::get<State>(fresh.Advance(100 * kMs).message);
  EXPECT_EQ(tripped.mode, Mode::kSafe);
  EXPECT_NE(tripped.status & kStatusWatchdogTripped, 0);
}

// A silent host: within watchdog_ms the terminal goes SAFE, and the chambers vent to below
// 5 kPa (a safe pressure for the fingers) within the bound the loop's parameters give.
TEST_F(TerminalModelTest, ASilentHostVentsToASafePressureWithinTheDeadline) {
  Run(500 * kMs, 1.5e5F);
  const std::int64_t silent_from = now_ns_ - 5 * kMs;  // the last SETPOINT
  std::int64_t safe_at = -1, vented_at = -1;
  for (; now_ns_ < silent_from + 1000 * kMs && vented_at < 0; now_ns_ += kMs) {
    last_ = std::get<State>(model_.Advance(now_ns_).message);
    if (safe_at < 0 && last_.mode == Mode::kSafe) safe_at = now_ns_;
    if (Highest(model_.pressures_gauge_pa()) < 5.0e3) vented_at = now_ns_;
  }
  ASSERT_GE(safe_at, 0);
  ASSERT_GE(vented_at, 0);
  EXPECT_NE(last_.status & kStatusWatchdogTripped, 0);
  EXPECT_EQ(model_.counters().watchdog_trips, 1u);
  EXPECT_GE(safe_at - silent_from, 100 * kMs);
  EXPECT_LE(safe_at - silent_from, 101 * kMs);
  // Venting 1.5 bar: the rate limit's ramp, then the lag's tail to 5 kPa.
  const PressureLoopParameters loop;
  const double bound_s =
      1.5e5 / loop.max_rate_pa_s + loop.time_constant_s * std::log(1.5e5 / 5.0e3);
  const double vent_s = (vented_at - safe_at) * 1e-9;
  EXPECT_LE(vent_s, bound_s + 0.002);
  EXPECT_GT(vent_s, 0.5 * bound_s);  // it is the loop that vents, not a jump
  std::printf(
      "terminal watchdog: SAFE %.1f ms after the last SETPOINT, < 5 kPa %.1f ms later "
      "(bound %.1f ms)\n",
      (safe_at - silent_from) * 1e-6, vent_s * 1e3, bound_s * 1e3);
  // The next SETPOINT takes it back.
  Run(now_ns_ + 10 * kMs, 1.0e5F);
  EXPECT_EQ(last_.mode, Mode::kPressure);
  EXPECT_EQ(last_.status & kStatusWatchdogTripped, 0);
}

}  // namespace
}  // namespace plexus::hand::valve
