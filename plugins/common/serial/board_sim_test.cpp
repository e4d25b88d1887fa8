#include "common/serial/board_sim.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/files.h"

namespace plexus::serial {
namespace {

using namespace std::chrono_literals;
using ::testing::HasSubstr;

Result<BoardSimOptions> Parse(std::vector<std::string> words,
                              std::span<const BoardSimFlag> extra = {}) {
  words.insert(words.begin(), "board_sim");
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  return ParseBoardSimOptions(static_cast<int>(argv.size()), argv.data(), extra);
}

TEST(BoardSimOptions, ReadsTheCommonFlagsAndTheProgramsOwn) {
  double angle = 0.0, resistor = 47000.0;
  const BoardSimFlag extra[] = {{"--angle", &angle, true}, {"--resistor", &resistor}};
  const Result<BoardSimOptions> options = Parse(
      {"--link",      "/tmp/x", "--duration",   "3",   "--seed",     "7", "--corrupt-every", "5",
       "--silent-at", "1",      "--silent-for", "2",   "--reset-at", "4", "--hangup-at",     "6",
       "--angle",     "-30",    "--resistor",   "1000"},
      extra);
  ASSERT_TRUE(options.ok()) << options.message();
  EXPECT_EQ(options->link, "/tmp/x");
  EXPECT_EQ(options->duration, 3.0);
  EXPECT_EQ(options->seed, 7u);
  EXPECT_EQ(options->corrupt_every, 5);
  EXPECT_EQ(options->silent_at, 1.0);
  EXPECT_EQ(options->silent_for, 2.0);
  EXPECT_EQ(options->reset_at, 4.0);
  EXPECT_EQ(options->hangup_at, 6.0);
  EXPECT_EQ(angle, -30.0);
  EXPECT_EQ(resistor, 1000.0);
  const Result<BoardSimOptions> defaults = Parse({});
  ASSERT_TRUE(defaults.ok());
  EXPECT_TRUE(defaults->link.empty());
  EXPECT_FALSE(defaults->silent_at || defaults->reset_at || defaults->hangup_at);
}

TEST(BoardSimOptions, SaysWhatIsWrongAndWhatIsValid) {
  double angle = 0.0;
  const BoardSimFlag extra[] = {{"--angle", &angle, true}};
  EXPECT_EQ(Parse({"--seed"}).message(), "--seed needs a value");
  EXPECT_EQ(Parse({"--duration", "-1"}).message(), "--duration takes a number >= 0, not \"-1\"");
  EXPECT_EQ(Parse({"--duration", "inf"}).message(), "--duration takes a number >= 0, not \"inf\"");
  EXPECT_EQ(Parse({"--angle", "x"}, extra).message(), "--angle takes a number, not \"x\"");
  EXPECT_EQ(Parse({"--speed", "1"}, extra).message(),
            "unknown flag --speed; flags: --link --duration --seed --angle --corrupt-every "
            "--silent-at --silent-for --reset-at --hangup-at");
}

TEST(BoardSimDevice, LinksTheDeviceAndUnlinksItWhenServingEnds) {
  const plexus::testing::TemporaryDirectory directory;
  BoardSimOptions options{.link = directory / "board", .duration = 0.0};
  ASSERT_TRUE(AnnounceBoardDevice("board_sim", options, "/dev/null").ok());
  EXPECT_EQ(std::filesystem::read_symlink(options.link), "/dev/null");
  ServeBoardSim("board_sim", options, "/dev/null", 1ms,
                {.host_started = [](auto) { return std::nullopt; },
                 .hangup = [] {},
                 .reset = [] {},
                 .tick = [](std::int64_t, double, bool) {}});
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(options.link)));
  options.link = directory / "missing/board";
  EXPECT_THAT(AnnounceBoardDevice("board_sim", options, "/dev/null").message(),
              HasSubstr("board_sim: cannot link " + options.link + " to /dev/null: "));
}

// The ticks fall on start + k period, so that the faults' times, counted from the host's first
// sign of life at tick 3, land on whole ticks however late the loop wakes.
TEST(BoardSimServe, PlaysTheFaultsOnTheHostsClock) {
  const BoardSimOptions options{
      .silent_at = 0.002, .reset_at = 0.004, .hangup_at = 0.006, .silent_for = 0.002};
  std::vector<std::string> events;
  int asked = 0;
  ServeBoardSim("board_sim", options, "/dev/null", 1ms,
                {.host_started =
                     [&](std::chrono::steady_clock::time_point tick) {
                       events.push_back("started?");
                       return ++asked == 4 ? std::optional(tick) : std::nullopt;
                     },
                 .hangup = [&] { events.push_back("hangup"); },
                 .reset = [&] { events.push_back("reset"); },
                 .tick =
                     [&](std::int64_t k, double t, bool silent) {
                       EXPECT_DOUBLE_EQ(t, k * 1e-3);
                       events.push_back(std::to_string(k) + (silent ? " silent" : ""));
                     }});
  EXPECT_EQ(events, (std::vector<std::string>{"started?", "0", "started?", "1", "started?", "2",
                                              "started?", "3", "4", "5 silent", "6 silent", "reset",
                                              "7", "8", "hangup"}));
}

TEST(BoardSimServe, StopsAtTheDuration) {
  const BoardSimOptions options{.duration = 0.0035};
  std::vector<std::int64_t> ticks;
  ServeBoardSim("board_sim", options, "/dev/null", 1ms,
                {.host_started = [](auto) { return std::nullopt; },
                 .hangup = [] {},
                 .reset = [] {},
                 .tick = [&](std::int64_t k, double, bool) { ticks.push_back(k); }});
  EXPECT_EQ(ticks, (std::vector<std::int64_t>{0, 1, 2, 3}));
}

}  // namespace
}  // namespace plexus::serial
