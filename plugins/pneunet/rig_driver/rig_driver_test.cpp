#include "pneunet/rig_driver/rig_driver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

#include "common/serial/driver_test_fixture.h"
#include "plexus/testing/captured_log.h"
#include "plexus/testing/component_harness.h"
#include "pneunet/rig_driver/simulated_board.h"
#include "std/common/test_util.h"
#include "support/files.h"

namespace plexus::pneunet {
namespace {

using namespace std::chrono_literals;
using plexus::msg::LinkHealth;
using plexus::msg::Scalar;
using plexus::testing::CapturedLog;
using plexus::testing::ComponentHarness;
using ::testing::Contains;
using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;
using Command = SimulatedBoard::Command;

// Generous: the board and the driver share two busy cores with other builds and tests.
constexpr auto kTimeout = 5s;

// The deadline tests judge when the driver closes the valve on the test's CLOCK_MONOTONIC
// (steady_clock), with a stale_deadline D of 0.4 s, from a moment the test knows exactly: just
// before the last reading left the board, or just before the last step began.
// - Never early, strictly: the duty 0 may reach the board no sooner than D after that moment.
//   The driver sees the reading (or the step) after it, and acts after its deadline; no load
//   can make it act sooner.
// - Never a deadline late: the driver's own moment of closing, the stamp of the warning its link
//   thread logs as it closes (taken by that thread as it logs), may come at most kLateness after
//   the deadline. Load can only add the link thread's wake-up latencies (when the reading
//   arrives, at the deadline), which unloaded are well under a millisecond; the test's steps
//   and the board's thread are not in this measure. kLateness is three quarters of D: more than
//   any wake-up delay seen under load (390 ms end to end at a load of 5 on two cores, board and
//   steps included), and less than D, so that a deadline twice as long (or four times) fails
//   however idle the machine: such a driver closes at 2 D at the earliest, past D + kLateness.
constexpr auto kDeadline = 400ms;
constexpr const char* kDeadlineParameter = "0.4";
constexpr auto kLateness = kDeadline * 3 / 4;

// A CLOCK_REALTIME stamp (a log line's) as a time of steady_clock (CLOCK_MONOTONIC): the offset
// between the two clocks, read now, is the same as when the line was logged but for NTP slewing,
// at most 0.5 ms per second.
Clock::time_point SteadyTimeOf(std::int64_t wall_time_ns) {
  const auto realtime_now = std::chrono::system_clock::now().time_since_epoch();
  const Clock::time_point steady_now = Clock::now();
  return steady_now - (realtime_now - std::chrono::nanoseconds(wall_time_ns));
}

// The resistance the README's divider formula gives, computed here rather than by the driver's
// rig::AdcToOhms: R = divider_resistor (divider_supply - V) / V, V = (adc + 0.5) / 1024 reference.
double DividerOhms(std::uint32_t adc, double resistor, double supply, double reference) {
  const double volts = (adc + 0.5) / 1024.0 * reference;
  return resistor * (supply - volts) / volts;
}

std::string Reading(std::uint32_t seq, std::uint32_t adc = 500) {
  return rig::Encode(rig::Reading{.seq = seq, .board_ms = seq * 10, .adc = adc});
}

Scalar Percent(double value) {
  Scalar sample;
  sample.value(value);
  return sample;
}

auto DutyIs(std::uint32_t permille) {
  return [permille](const Command& command) { return command.duty_permille == permille; };
}

// Lines of `log` that contain `text`.
std::size_t CountLines(const std::vector<std::string>& log, const std::string& text) {
  return std::count_if(log.begin(), log.end(), [&](const std::string& line) {
    return line.find(text) != std::string::npos;
  });
}

class RigDriverTest : public serial::DriverTestFixture {
 protected:
  RigDriverTest()
      : DriverTestFixture(std::make_unique<RigDriver>(),
                          {.defaults = {{"stale_deadline", "0.1"}, {"reconnect_interval", "0.05"}},
                           .timeout = kTimeout}) {}
  bool Connected() { return Health().connected(); }
};

TEST(RigDriverTopology, DeclaresItsPortsAndParameters) {
  RigDriver driver;
  std_blocks::test::ExpectPeriodic(driver, 100.0);
  std_blocks::test::ExpectPorts(
      driver,
      {{.name = "duty", .required = false, .direct_feedthrough = false},
       {.name = "resistance", .direction = PortDirection::kOutput},
       {.name = "applied_duty", .direction = PortDirection::kOutput},
       {.name = "health", .direction = PortDirection::kOutput, .type = "plexus::msg::LinkHealth"}});
  std::vector<std::string> bauds;
  for (const auto& choice : serial::kBaudRates) bauds.emplace_back(choice.name);
  std_blocks::test::ExpectParameters(
      driver,
      {{.name = "device", .type = ParameterType::kString, .default_value = "/dev/ttyACM0"},
       {.name = "baud", .type = ParameterType::kEnum, .default_value = "115200", .choices = bauds},
       {.name = "divider_resistor", .default_value = 47000.0, .min = 1.0, .unit = "ohm"},
       {.name = "divider_supply", .default_value = 5.0, .min = 0.1, .max = 50.0, .unit = "V"},
       {.name = "adc_reference", .default_value = 5.0, .min = 0.1, .max = 50.0, .unit = "V"},
       {.name = "stale_deadline", .default_value = 0.2, .min = 0.005, .max = 10.0, .unit = "s"},
       {.name = "reconnect_interval", .default_value = 0.5, .min = 0.01, .max = 60.0, .unit = "s"},
       {.name = "command_rate", .default_value = 30.0, .min = 1.0, .max = 1000.0, .unit = "Hz"}});
}

TEST_F(RigDriverTest, RefusesLockstepRunsAndAnEmptyDevice) {
  ExpectRefusesLockstepRunsAndAnEmptyAddress(
      std::make_unique<RigDriver>(),
      "configure failed: talks to the real rig, which a lockstep (--sim) run cannot wait for; "
      "simulate the rig with pneunet/Actuator instead",
      "parameters refused: device is empty: name the board's serial device");
}

TEST_F(RigDriverTest, StreamsReadingsAsResistancesWithoutFaults) {
  SimulatedBoard board;
  // A long deadline: the board falls silent before the checks, which must not see it stale.
  Start(board.slave_path(), {{"divider_resistor", "33000"},
                             {"divider_supply", "4.5"},
                             {"adc_reference", "4.8"},
                             {"baud", "57600"},
                             {"stale_deadline", "2"}});
  board.Reset();
  board.set_adc(612);
  board.StartStreaming(10ms);
  ASSERT_TRUE(StepUntil([&] { return Health().frames_ok() >= 30; }));
  board.StopStreaming();
  // Every reading (all frames but the hello) becomes one resistance sample.
  ASSERT_TRUE(
      StepUntil([&] { return harness_.Written("resistance") == Health().frames_ok() - 1; }, 500ms));

  const LinkHealth health = Health();
  EXPECT_TRUE(health.connected());
  EXPECT_FALSE(health.stale());
  EXPECT_EQ(health.connects(), 1u);
  ExpectNoFaults(health);
  EXPECT_EQ(health.sequence_gaps(), 0u);
  EXPECT_EQ(health.stale_events(), 0u);
  // V = 612.5 / 1024 * 4.8 = 2.87109375 V across the resistor, 1.62890625 V across the sensor.
  EXPECT_DOUBLE_EQ(harness_.Latest<Scalar>("resistance").value(),
                   DividerOhms(612, 33000.0, 4.5, 4.8));
  EXPECT_NEAR(harness_.Latest<Scalar>("resistance").value(), 33000.0 * 1.62890625 / 2.87109375,
              1e-9);
  EXPECT_GT(health.frames_sent(), 0u);
  EXPECT_EQ(board.faults_received(), 0u);  // what the host sends parses on the board
}

TEST_F(RigDriverTest, AReadThatFillsItsBufferExactlyIsNoEndOfFile) {
  // The link reads in 512-byte chunks and reads again after a full one; with nothing more
  // waiting, that read must not look like the board going away.
  SimulatedBoard board;
  Start(board.slave_path(), {{"stale_deadline", "2"}});
  board.Reset();
  ASSERT_TRUE(StepUntil([&] { return Health().frames_ok() >= 1; }));
  board.SendRaw(std::string(512, 'x'));  // garbage between lines: 512 bytes discarded
  ASSERT_TRUE(StepUntil([&] { return Health().bytes_discarded() >= 512; }));
  board.SendReading(600);
  ASSERT_TRUE(StepUntil([&] { return Health().frames_ok() >= 2; }));
  EXPECT_EQ(Health().disconnects(), 0u);
  EXPECT_EQ(Health().connects(), 1u);
}

TEST_F(RigDriverTest, SendsTheCommandedDutyAndPublishesTheDutyTheBoardApplies) {
  SimulatedBoard board;
  Start(board.slave_path());
  board.StartStreaming(10ms);
  harness_.Feed("duty", Percent(42.5));
  ASSERT_TRUE(StepUntil([&] { return board.applied_duty_permille() == 425; }));
  ASSERT_TRUE(StepUntil([&] {
    return harness_.Written("applied_duty") > 0 &&
           harness_.Latest<Scalar>("applied_duty").value() == 42.5;
  }));
  // Out-of-range commands are clamped, as a PWM output clamps.
  harness_.Feed("duty", Percent(250.0));
  ASSERT_TRUE(StepUntil([&] { return board.applied_duty_permille() == 1000; }));
  harness_.Feed("duty", Percent(-3.0));
  ASSERT_TRUE(StepUntil([&] { return board.applied_duty_permille() == 0; }));
}

TEST_F(RigDriverTest, CountsEveryDamagedLineLogsItsPlaceAndKeepsEveryGoodOne) {
  SimulatedBoard board;
  CapturedLog log;
  Start(board.slave_path());
  ASSERT_TRUE(StepUntil([&] { return Connected(); }));

  std::string corrupted = Reading(2);
  corrupted[5] = '9';  // the checksum no longer matches
  const std::string truncated = Reading(4).substr(0, 8);
  const std::string malformed = "$S,6,1,2*4A\n";  // a valid checksum over too few fields
  const std::string noise = "\x01\x02noise";
  const std::string stream = Reading(0) + noise + Reading(1) + corrupted + Reading(3) + truncated +
                             Reading(5) + malformed + Reading(7);
  board.SendRaw(stream);
  ASSERT_TRUE(StepUntil([&] { return Health().frames_ok() == 5; }));
  // Nothing is pending: a last step sees everything.
  Step();

  const LinkHealth health = Health();
  EXPECT_EQ(health.bad_checksum(), 1u);
  EXPECT_EQ(health.truncated(), 1u);
  EXPECT_EQ(health.malformed(), 1u);
  EXPECT_EQ(health.bytes_discarded(),
            noise.size() + corrupted.size() + truncated.size() + malformed.size());
  // 2 (corrupted), 4 (truncated) and 6 (malformed) are missing from the sequence.
  EXPECT_EQ(health.sequence_gaps(), 3u);
  EXPECT_EQ(health.frames_missed(), 3u);
  EXPECT_EQ(harness_.Written("resistance"), 5u);

  const std::string device = board.slave_path();
  const std::vector<std::string> lines = log.Lines();
  const std::size_t noise_at = Reading(0).size();
  EXPECT_THAT(lines, Contains("WARN under_test: " + device + " byte " + std::to_string(noise_at) +
                              ": 7 bytes outside any line: \"\\x01\\x02noise\""));
  const std::size_t corrupted_at = noise_at + noise.size() + Reading(1).size();
  EXPECT_THAT(lines, Contains(HasSubstr(device + " byte " + std::to_string(corrupted_at) +
                                        ": bad checksum in \"$S,2,90,")));
  EXPECT_THAT(lines,
              Contains(HasSubstr(": truncated line \"$S,4,40,\" (a new line starts at byte")));
  EXPECT_THAT(lines, Contains(HasSubstr("\"$S,6,1,2*4A\" has 3 fields; a reading has 4")));
  const std::size_t reading_3_at = corrupted_at + corrupted.size();
  EXPECT_THAT(lines,
              Contains("WARN under_test: " + device + " byte " + std::to_string(reading_3_at) +
                       ": reading 3 follows reading 1 (1 missing)"));
}

TEST_F(RigDriverTest, RateLimitsFaultLinesAndSaysHowManyItLeftOut) {
  SimulatedBoard board;
  CapturedLog log;
  Start(board.slave_path());
  ASSERT_TRUE(StepUntil([&] { return Connected(); }));
  std::string flood;
  for (int i = 0; i < 100; ++i) flood += "junk\n";
  board.SendRaw(flood);
  ASSERT_TRUE(StepUntil([&] { return Health().bytes_discarded() == 400; }));
  ASSERT_TRUE(StepUntil(
      [&] { return CountLines(log.Lines(), "in the last second were not logged") == 1; }, 3s));
  EXPECT_EQ(CountLines(log.Lines(), "bytes outside any line"), 10u);
}

TEST_F(RigDriverTest, ABoardResetMidStreamIsCountedAndTheStreamGoesOn) {
  SimulatedBoard board;
  CapturedLog log;
  Start(board.slave_path());
  board.Reset(0x01);
  board.StartStreaming(10ms);
  ASSERT_TRUE(StepUntil([&] { return Health().frames_ok() >= 10; }));
  board.SendRaw("$S,99,12");  // the reset cuts a line short
  board.Reset(0x02);
  const std::uint64_t before = Health().frames_ok();
  ASSERT_TRUE(StepUntil([&] { return Health().frames_ok() >= before + 10; }));

  const LinkHealth health = Health();
  EXPECT_EQ(health.device_resets(), 1u);  // the first hello is the board starting, not a reset
  EXPECT_EQ(health.truncated(), 1u);
  EXPECT_EQ(health.sequence_gaps(), 0u);  // the hello restarts the count
  EXPECT_FALSE(health.stale());
  const std::vector<std::string> lines = log.Lines();
  EXPECT_THAT(lines, Contains(HasSubstr("board on " + board.slave_path() +
                                        " started: protocol 1, reset cause 0x01")));
  EXPECT_THAT(lines, Contains(HasSubstr(": the board reset (reset cause 0x02)")));
}

TEST_F(RigDriverTest, ASequenceRestartWithoutAHelloIsAResetToo) {
  SimulatedBoard board;
  Start(board.slave_path());
  ASSERT_TRUE(StepUntil([&] { return Connected(); }));
  board.SendRaw(Reading(0) + Reading(1) + Reading(2) + Reading(0) + Reading(1));
  ASSERT_TRUE(StepUntil([&] { return Health().frames_ok() == 5; }));
  EXPECT_EQ(Health().device_resets(), 1u);
  EXPECT_EQ(Health().sequence_gaps(), 0u);
}

TEST_F(RigDriverTest, ASilentBoardGetsDutyZeroAtTheDeadline) {
  SimulatedBoard board;
  CapturedLog log;
  Start(board.slave_path(), {{"stale_deadline", kDeadlineParameter}});
  harness_.Feed("duty", Percent(60.0));
  // The test sends the readings itself, so that it knows when the last one left.
  Clock::time_point last_sent;
  ASSERT_TRUE(StepUntil([&] {
    last_sent = Clock::now();
    board.SendReading(500);
    return board.applied_duty_permille() == 600;
  }));

  // From here the board is silent.
  std::optional<Command> closed;
  ASSERT_TRUE(StepUntil([&] {
    closed = board.WaitForCommand(DutyIs(0), 0ms, last_sent);
    return closed.has_value();
  }));
  const std::optional<std::int64_t> closing = log.FirstWallTimeOf("no valid reading from");
  ASSERT_TRUE(closing.has_value());
  const auto ms = [](Clock::duration d) { return std::chrono::duration<double, std::milli>(d); };
  const Clock::duration to_decision = SteadyTimeOf(*closing) - last_sent;
  const Clock::duration to_board = closed->received - last_sent;
  RecordProperty("last_reading_to_duty_zero_ms", std::to_string(ms(to_board).count()));
  std::printf(
      "last reading -> driver closes %.1f ms, duty 0 on the wire %.1f ms (deadline %.0f ms)\n",
      ms(to_decision).count(), ms(to_board).count(), ms(kDeadline).count());
  EXPECT_GE(to_board, kDeadline);
  EXPECT_LE(to_decision, kDeadline + kLateness);
  ASSERT_TRUE(StepUntil([&] { return Health().stale(); }));
  EXPECT_EQ(Health().stale_events(), 1u);
  // It stays closed while the board is silent, whatever the input says.
  harness_.Feed("duty", Percent(80.0));
  Step();
  EXPECT_FALSE(board.WaitForCommand(DutyIs(800), 200ms, last_sent).has_value());

  // Fresh readings: the valve follows the input again.
  board.StartStreaming(10ms);
  ASSERT_TRUE(StepUntil([&] { return board.applied_duty_permille() == 800; }));
  EXPECT_FALSE(Health().stale());
}

TEST_F(RigDriverTest, AComponentThatStopsSteppingGetsTheValveClosed) {
  SimulatedBoard board;
  CapturedLog log;
  Start(board.slave_path(), {{"stale_deadline", kDeadlineParameter}});
  board.StartStreaming(10ms);
  harness_.Feed("duty", Percent(60.0));
  ASSERT_TRUE(StepUntil([&] { return board.applied_duty_permille() == 600; }));
  // The host stops stepping (an executor stuck elsewhere) after one last step: the readings stay
  // fresh, the command does not.
  const Clock::time_point last_step = Clock::now();
  ASSERT_EQ(Step(), StepResult::kOk);
  const std::optional<Command> closed = board.WaitForCommand(DutyIs(0), kTimeout, last_step);
  ASSERT_TRUE(closed.has_value());
  const std::optional<std::int64_t> closing = log.FirstWallTimeOf("not stepped for");
  ASSERT_TRUE(closing.has_value());
  // The deadline runs from when the next step was due: one period (10 ms) after the last.
  const Clock::duration allowed = kDeadline + 10ms;
  EXPECT_GE(closed->received - last_step, allowed);
  EXPECT_LE(SteadyTimeOf(*closing) - last_step, allowed + kLateness);
  EXPECT_THAT(log.Lines(), Contains(HasSubstr("not stepped for 0.4 s past its period: valve "
                                              "closed (duty 0) until it steps again")));
  ASSERT_TRUE(StepUntil([&] { return board.applied_duty_permille() == 600; }));
  EXPECT_FALSE(Health().stale());  // the readings were fine throughout
}

TEST_F(RigDriverTest, RepeatedReadingsAreStaleData) {
  SimulatedBoard board;
  CapturedLog log;
  Start(board.slave_path(), {{"stale_deadline", kDeadlineParameter}});
  harness_.Feed("duty", Percent(50.0));
  ASSERT_TRUE(StepUntil([&] { return Connected(); }));
  const Clock::time_point fresh_sent = Clock::now();
  board.SendRaw(Reading(0) + Reading(1));
  std::optional<Command> opened;
  ASSERT_TRUE(StepUntil([&] {
    opened = board.WaitForCommand(DutyIs(500), 0ms, fresh_sent);
    return opened.has_value();
  }));
  // A board stuck sending one reading: the valve closes at the deadline all the same. (The
  // duty 0 looked for comes after the valve opened: until the readings came, it was closed.)
  std::optional<Command> closed;
  while (!closed && Clock::now() - fresh_sent < kTimeout) {
    board.SendRaw(Reading(1));
    Step();
    closed = board.WaitForCommand(DutyIs(0), 10ms, opened->received);
  }
  ASSERT_TRUE(closed.has_value());
  const std::optional<std::int64_t> closing = log.FirstWallTimeOf("no valid reading from");
  ASSERT_TRUE(closing.has_value());
  EXPECT_GE(closed->received - fresh_sent, kDeadline);
  EXPECT_LE(SteadyTimeOf(*closing) - fresh_sent, kDeadline + kLateness);
  ASSERT_TRUE(StepUntil([&] { return Health().stale(); }));
  EXPECT_GT(Health().sequence_gaps(), 0u);
  EXPECT_EQ(harness_.Written("resistance"), 2u);  // old data is not published
}

TEST_F(RigDriverTest, ABoardOfAnotherProtocolVersionKeepsTheValveClosed) {
  SimulatedBoard board;
  CapturedLog log;
  Start(board.slave_path());
  harness_.Feed("duty", Percent(90.0));
  board.SendRaw(rig::Encode(rig::Hello{.firmware = rig::kProtocolVersion + 1, .reset_cause = 2}));
  for (int i = 0; i < 20; ++i) board.SendReading(600);
  ASSERT_TRUE(StepUntil([&] { return Health().frames_ok() >= 21 && Health().frames_sent() >= 5; }));
  EXPECT_EQ(harness_.Written("resistance"), 0u);  // its readings are not trusted
  EXPECT_TRUE(Health().stale());
  for (const Command& command : board.Commands()) EXPECT_EQ(command.duty_permille, 0u);
  EXPECT_EQ(
      CountLines(log.Lines(), "the board on " + board.slave_path() +
                                  " speaks protocol 2, "
                                  "this driver 1: its readings are ignored and the valve stays "
                                  "closed; flash plugins/pneunet/rig_driver/firmware/pneunet_rig"),
      1);
}

TEST_F(RigDriverTest, ABoardThatNeverSpeaksKeepsTheValveClosedAndIsReported) {
  SimulatedBoard board;
  CapturedLog log;
  Start(board.slave_path());
  harness_.Feed("duty", Percent(90.0));
  ASSERT_TRUE(StepUntil([&] { return Health().frames_sent() >= 5; }));
  for (const Command& command : board.Commands()) EXPECT_EQ(command.duty_permille, 0u);
  EXPECT_TRUE(Health().stale());
  ASSERT_TRUE(StepUntil([&] {
    return CountLines(log.Lines(), "no reading from " + board.slave_path() +
                                       " since connecting 0.1 s ago (is pneunet_rig flashed, at "
                                       "115200 baud?); the valve stays closed") == 1;
  }));
}

TEST_F(RigDriverTest, StartsWithoutTheBoardAndReconnectsWhenItComesBack) {
  // The device is a link, as /dev/serial/by-id/... is: it appears and disappears with the board.
  testing::TemporaryDirectory directory;
  const std::string device = directory / "board";
  const auto plug_in = [&](const SimulatedBoard& board) {
    std::filesystem::create_symlink(board.slave_path(), directory / "board.new");
    std::filesystem::rename(directory / "board.new", device);  // atomic, as udev's
  };
  CapturedLog log;
  Start(device);
  ASSERT_TRUE(StepUntil([&] {
    return CountLines(log.Lines(), "cannot open " + device +
                                       ": No such file or directory; trying again every 0.05 s") ==
           1;
  }));
  EXPECT_FALSE(Connected());
  EXPECT_TRUE(Health().stale());

  harness_.Feed("duty", Percent(30.0));
  auto first = std::make_unique<SimulatedBoard>();
  plug_in(*first);
  first->StartStreaming(10ms);
  ASSERT_TRUE(StepUntil([&] { return first->applied_duty_permille() == 300; }));
  EXPECT_EQ(Health().connects(), 1u);

  // Unplugged in the middle of a line.
  first->StopStreaming();
  first->SendRaw("$S,77,1");
  // A partial line is silent until the link goes; bytes still unread when the board hangs up
  // would go with the link, so the test waits until the driver has read them.
  ASSERT_TRUE(first->WaitUntilHostRead(kTimeout));
  first->Hangup();
  std::filesystem::remove(device);
  ASSERT_TRUE(StepUntil([&] { return !Connected(); }));
  LinkHealth health = Health();
  EXPECT_EQ(health.disconnects(), 1u);
  EXPECT_EQ(health.truncated(), 1u);
  EXPECT_TRUE(health.stale());
  EXPECT_THAT(log.Lines(), Contains(HasSubstr("truncated line \"$S,77,1\" (the link was lost)")));
  EXPECT_THAT(log.Lines(), Contains(HasSubstr("lost " + device + " (")));

  // Plugged in again: a new PTY behind the same name.
  SimulatedBoard second;
  plug_in(second);
  second.Reset();
  second.StartStreaming(10ms);
  ASSERT_TRUE(StepUntil([&] { return second.applied_duty_permille() == 300; }));
  health = Health();
  EXPECT_TRUE(health.connected());
  EXPECT_FALSE(health.stale());
  EXPECT_EQ(health.connects(), 2u);
  EXPECT_EQ(health.disconnects(), 1u);
  EXPECT_EQ(health.device_resets(), 0u);  // a new connection's hello is a start, not a reset
}

TEST_F(RigDriverTest, ANonFiniteDutyClosesTheValveAndFaults) {
  SimulatedBoard board;
  Start(board.slave_path());
  board.StartStreaming(10ms);
  harness_.Feed("duty", Percent(70.0));
  ASSERT_TRUE(StepUntil([&] { return board.applied_duty_permille() == 700; }));
  harness_.Feed("duty", Percent(std::nan("")));
  const Clock::time_point faulted = Clock::now();
  EXPECT_EQ(Step(), StepResult::kError);
  EXPECT_TRUE(board.WaitForCommand(DutyIs(0), kTimeout, faulted).has_value());
}

TEST_F(RigDriverTest, DeactivateClosesTheValveBeforeLettingGo) {
  SimulatedBoard board;
  Start(board.slave_path());
  board.StartStreaming(10ms);
  harness_.Feed("duty", Percent(70.0));
  ASSERT_TRUE(StepUntil([&] { return board.applied_duty_permille() == 700; }));
  const Clock::time_point stopping = Clock::now();
  harness_.Deactivate();
  ASSERT_TRUE(board.WaitForCommand(DutyIs(0), 1s, stopping).has_value());
  EXPECT_EQ(board.Commands().back().duty_permille, 0u);
  EXPECT_EQ(board.applied_duty_permille(), 0u);
}

TEST_F(RigDriverTest, StepsAllocateNothing) {
  SimulatedBoard board;
  Start(board.slave_path());
  board.StartStreaming(5ms);
  ASSERT_TRUE(StepUntil([&] { return Health().frames_ok() > 0; }));
  const std::uint64_t readings_before = harness_.Written("resistance");
  EXPECT_EQ(
      AllocationsInSteps(
          500, [&](int k) { harness_.Feed("duty", Percent(50.0 + 40.0 * std::sin(k * 0.05))); }),
      0u);
  EXPECT_GT(harness_.Written("resistance"), readings_before + 100);  // the steps had readings
}

}  // namespace
}  // namespace plexus::pneunet
