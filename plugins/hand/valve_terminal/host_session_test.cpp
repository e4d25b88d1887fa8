#include "hand/valve_terminal/host_session.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hand/valve_terminal/terminal_model.h"

namespace plexus::hand::valve {
namespace {

using ::testing::HasSubstr;
constexpr std::int64_t kMs = 1000000;

// The host session against the terminal model, both on one injected clock, datagrams handed
// across by the test.
class HostSessionTest : public ::testing::Test {
 protected:
  HostSessionTest() { link_.Reset(); }
  // Runs 1 ms ticks up to `until_ns`: the host's due datagrams to the terminal (unless the host
  // is silent), a STATE back every 5 ms (unless the terminal is).
  void Run(std::int64_t until_ns, bool command, bool terminal_talks = true) {
    for (; now_ns_ < until_ns; now_ns_ += kMs) {
      if (command) session_.Command(command_, now_ns_);
      while (const auto out = session_.Due(now_ns_)) {
        ++sent_;
        terminal_.Receive(out->bytes, now_ns_);
      }
      if (now_ns_ % (5 * kMs) == 0) {
        const std::string state = Encode(terminal_.Advance(now_ns_));
        std::string error;
        if (terminal_talks && session_.Received(state, now_ns_, error)) ++states_;
      }
      session_.CheckFreshness(now_ns_);
    }
  }
  serial::LinkCounters link_;
  HostSession session_{{.config = TerminalModel::DefaultConfig(kStandardAtmospherePa)}, link_};
  TerminalModel terminal_{{}};
  Pressures command_ = [] {
    Pressures p;
    p.fill(static_cast<float>(kStandardAtmospherePa + 1.0e5));
    return p;
  }();
  std::int64_t now_ns_ = 0;
  int sent_ = 0, states_ = 0;
};

TEST_F(HostSessionTest, SendsConfigUntilEchoedThenASetpointEveryPeriod) {
  Run(100 * kMs, true);
  EXPECT_TRUE(session_.config_acknowledged());
  EXPECT_EQ(terminal_.counters().configs, 1u);
  EXPECT_EQ(terminal_.counters().setpoints, 20u);  // 100 ms / 5 ms
  EXPECT_EQ(terminal_.mode(), Mode::kPressure);
  EXPECT_FALSE(link_.stale);
}

// The setpoints input silent: SAFE is sent from the watchdog's deadline on, not the last setpoint.
TEST_F(HostSessionTest, ASilentInputCommandsSafeAtTheHostWatchdog) {
  Run(300 * kMs, true);
  const std::int64_t last_command = now_ns_ - kMs;
  std::int64_t safe_at = -1;
  for (; now_ns_ < last_command + 500 * kMs && safe_at < 0;) {
    Run(now_ns_ + kMs, false);
    if (session_.host_safe()) safe_at = now_ns_ - kMs;
  }
  ASSERT_GE(safe_at, 0);
  EXPECT_GE(safe_at - last_command, 100 * kMs);
  EXPECT_LE(safe_at - last_command, 105 * kMs);  // the next send period
  Run(now_ns_ + 200 * kMs, false);
  EXPECT_EQ(terminal_.mode(), Mode::kSafe);
  EXPECT_LT(terminal_.pressures_gauge_pa()[0], 5.0e3);  // vented
  EXPECT_EQ(session_.counters().host_watchdog_trips, 1u);
  EXPECT_EQ(terminal_.counters().watchdog_trips, 0u);  // SAFE came by command, fed the watchdog
  Run(now_ns_ + 20 * kMs, true);
  EXPECT_FALSE(session_.host_safe());
}

TEST_F(HostSessionTest, VentSendsSafeAtOnce) {
  Run(100 * kMs, true);
  ASSERT_EQ(terminal_.mode(), Mode::kPressure);
  EXPECT_EQ(terminal_.Receive(session_.Vent().bytes, now_ns_), "");
  EXPECT_EQ(terminal_.mode(), Mode::kSafe);
  EXPECT_TRUE(session_.host_safe());
  EXPECT_EQ(terminal_.counters().watchdog_trips, 0u);
}

TEST_F(HostSessionTest, ASilentTerminalGoesStaleOnceAndIsCounted) {
  Run(100 * kMs, true);
  ASSERT_FALSE(link_.stale);
  const std::int64_t silent_from = now_ns_;
  std::int64_t stale_at = -1;
  for (; now_ns_ < silent_from + 500 * kMs && stale_at < 0;) {
    Run(now_ns_ + kMs, true, false);
    if (link_.stale) stale_at = now_ns_ - kMs;
  }
  ASSERT_GE(stale_at, 0);
  EXPECT_LE(stale_at - silent_from, 200 * kMs);
  EXPECT_GE(stale_at - silent_from, 190 * kMs);
  // Stale: the CONFIG goes out again, for a terminal that may come back restarted.
  const std::uint64_t configs = terminal_.counters().configs;
  EXPECT_FALSE(session_.config_acknowledged());
  Run(now_ns_ + 100 * kMs, true, false);
  EXPECT_EQ(link_.stale_events.load(), 1u);
  EXPECT_GT(terminal_.counters().configs, configs);
  Run(now_ns_ + 100 * kMs, true);  // back: fresh
  EXPECT_FALSE(link_.stale);
  EXPECT_TRUE(session_.config_acknowledged());
}

TEST_F(HostSessionTest, CountsEveryFaultAndTakesNone) {
  Run(50 * kMs, true);
  std::string error;
  std::string state = Encode(terminal_.Advance(now_ns_));
  ASSERT_TRUE(session_.Received(state, now_ns_, error));
  EXPECT_FALSE(session_.Received(state, now_ns_, error));  // duplicated
  EXPECT_THAT(error, HasSubstr("reordered or duplicated"));
  std::string other_version = Encode(terminal_.Advance(now_ns_));
  other_version[2] = 2;
  EXPECT_FALSE(session_.Received(other_version, now_ns_, error));
  EXPECT_THAT(error, HasSubstr("byte 2 (version)"));
  EXPECT_FALSE(session_.Received("\x01\x02\x03 garbage garbage", now_ns_, error));
  EXPECT_FALSE(session_.Received(state.substr(0, 20), now_ns_, error));
  EXPECT_EQ(session_.counters().stale_dropped, 1u);
  EXPECT_EQ(session_.counters().bad_version, 1u);
  EXPECT_EQ(link_.malformed.load(), 2u);
  EXPECT_EQ(link_.truncated.load(), 1u);
  // The STATE skipped by the damaged one is a gap of one.
  ASSERT_TRUE(session_.Received(Encode(terminal_.Advance(now_ns_)), now_ns_, error));
  EXPECT_EQ(link_.sequence_gaps.load(), 1u);
  EXPECT_EQ(link_.frames_missed.load(), 1u);
}

}  // namespace
}  // namespace plexus::hand::valve
