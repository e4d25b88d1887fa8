#include "command_line.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace plexus::campaign {
namespace {

const std::vector<cli::OptionSpec> kOptions = {{"trials", "N", "trials"},
                                               {"seed", "N", "seed"},
                                               {"offset", "DEG", "offset"},
                                               {"jobs", "N", "jobs"},
                                               {"list", "X,X", "list"}};

// A command line of `words` after the tool's name.
struct Line {
  explicit Line(std::vector<std::string> words) : words_(std::move(words)) {
    words_.insert(words_.begin(), "tool");
    for (std::string& word : words_) argv_.push_back(word.data());
  }
  CommandLine Parse() {
    return CommandLine("tool", static_cast<int>(argv_.size()), argv_.data(), kOptions,
                       "tool [options]", "Does things.");
  }
  std::vector<std::string> words_;
  std::vector<char*> argv_;
};

TEST(ParseNumbers, ReadsACommaSeparatedListOrNothing) {
  EXPECT_EQ(ParseNumbers("1,2.5,-3"), (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(ParseNumbers(""), std::vector<double>{});
  EXPECT_FALSE(ParseNumbers("1,x").has_value());
}

TEST(CommandLine, ReadsEachGivenOptionIntoItsSetting) {
  Line words({"--trials", "3", "--seed", "4294967297", "--offset", "-1.5", "--list", "1,2"});
  CommandLine line = words.Parse();
  EXPECT_FALSE(line.Finished());
  int trials = 25, jobs = 2;
  std::uint64_t seed = 1;
  double offset = 45;
  std::vector<double> list = {9};
  line.Integer("trials", trials);
  line.Integer("seed", seed);
  line.Integer("jobs", jobs, 1, 64);  // not given: untouched
  line.Real("offset", offset);
  line.Numbers("list", list);
  EXPECT_FALSE(line.Invalid());
  EXPECT_EQ(trials, 3);
  EXPECT_EQ(seed, 4294967297u);
  EXPECT_EQ(jobs, 2);
  EXPECT_EQ(offset, -1.5);
  EXPECT_EQ(list, (std::vector<double>{1, 2}));
}

TEST(CommandLine, NamesTheFirstInvalidOptionInTheOrderRead) {
  Line words({"--trials", "4294967297", "--jobs", "65", "--offset", "x"});
  CommandLine line = words.Parse();
  int trials = 25, jobs = 2;
  double offset = 45;
  line.Integer("jobs", jobs, 1, 64);
  line.Integer("trials", trials);  // out of int's range, not 1
  line.Real("offset", offset);
  EXPECT_EQ(trials, 25);
  EXPECT_EQ(jobs, 2);
  EXPECT_EQ(offset, 45);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(line.Invalid(), cli::kExitBadArguments);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "tool: --jobs 65 is not valid\n");
}

TEST(CommandLine, FinishesOnHelpAndOnWhatItCannotParse) {
  Line help({"--help"});
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(help.Parse().Finished(), cli::kExitOk);
  const std::string text = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(text.find("tool [options]"), std::string::npos) << text;
  EXPECT_NE(text.find("Does things."), std::string::npos) << text;
  for (const auto& [words, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"extra"}, "tool: takes no positional arguments\n"}, {{"--unknown"}, "tool: "}}) {
    Line line(words);
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(line.Parse().Finished(), cli::kExitBadArguments);
    EXPECT_EQ(::testing::internal::GetCapturedStderr().substr(0, message.size()), message);
  }
}

TEST(RunWithPlugins, PassesTheCodeOnAndTurnsAnExceptionIntoAFailure) {
  EXPECT_EQ(RunWithPlugins("tool", [](internal::PluginCatalog&) { return 7; }), 7);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(
      RunWithPlugins("tool",
                     [](internal::PluginCatalog&) -> int { throw std::runtime_error("no graph"); }),
      cli::kExitFailed);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "tool: no graph\n");
}

}  // namespace
}  // namespace plexus::campaign
