// The command-line conventions every plexus verb shares (core/src/cli/arguments.h).
#include "cli/arguments.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

namespace plexus::cli {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::vector<OptionSpec> kOptions = {
    {"count", "N", "how many", false, 'n'},
    {"verbose", "", "more", false, 'v'},
    {"once", "", "one", false, '1'},
    {"expect", "CRITERION", "criteria", true},
};

TEST(ParseArguments, ShortAliasesTakeTheirValueLikeTheLongForm) {
  auto parsed =
      ParseArguments({"-n", "5", "-v", "topic", "--expect", "a>1", "--expect=b<2"}, kOptions);
  ASSERT_TRUE(parsed.ok()) << parsed.message();
  EXPECT_EQ(parsed->Value("count"), "5");
  EXPECT_TRUE(parsed->Has("verbose"));
  EXPECT_THAT(parsed->All("expect"), ElementsAre("a>1", "b<2"));
  EXPECT_THAT(parsed->positionals, ElementsAre("topic"));
}

TEST(ParseArguments, ADigitAliasIsAnOptionOnlyWhereOneIsDeclared) {
  auto parsed = ParseArguments({"-1", "-2", "-1.5"}, kOptions);
  ASSERT_TRUE(parsed.ok()) << parsed.message();
  EXPECT_TRUE(parsed->Has("once"));
  EXPECT_THAT(parsed->positionals, ElementsAre("-2", "-1.5"));
}

TEST(ParseArguments, DoubleDashEndsTheOptions) {
  auto parsed = ParseArguments({"-v", "--", "-n", "--count"}, kOptions);
  ASSERT_TRUE(parsed.ok()) << parsed.message();
  EXPECT_TRUE(parsed->Has("verbose"));
  EXPECT_FALSE(parsed->Has("count"));
  EXPECT_THAT(parsed->positionals, ElementsAre("-n", "--count"));
}

TEST(ParseArguments, AnUnknownShortOptionListsTheValidOnes) {
  const auto unknown = ParseArguments({"-x"}, kOptions);
  EXPECT_EQ(unknown.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(unknown.message(),
              HasSubstr("unknown option -x; valid options: --count (-n) --verbose (-v)"));
  EXPECT_EQ(ParseArguments({"-n"}, kOptions).message(), "option --count needs a value (N)");
  EXPECT_EQ(ParseArguments({"-n", "1", "--count", "2"}, kOptions).message(),
            "option --count given twice");
}

TEST(ExitCodeFor, MapsBadArgumentsAndDdsFailuresAndTheRestToFailed) {
  EXPECT_EQ(ExitCodeFor(Status::Ok()), kExitOk);
  EXPECT_EQ(ExitCodeFor(Status::InvalidArgument("--count")), kExitBadArguments);
  EXPECT_EQ(ExitCodeFor(Status::Unavailable("no participant")), kExitDdsError);
  for (const Status& other :
       {Status::Error("x"), Status::NotFound("x"), Status::FailedPrecondition("x"),
        Status::OutOfRange("x"), Status::DataLoss("x"), Status::Internal("x")}) {
    EXPECT_EQ(ExitCodeFor(other), kExitFailed) << StatusCodeName(other.code());
  }
}

TEST(FormatHelp, ShowsShortAliases) {
  const std::string help = FormatHelp("plexus x", "Does x.", kOptions);
  EXPECT_THAT(help, HasSubstr("  -n, --count N"));
  EXPECT_THAT(help, HasSubstr("  --expect CRITERION"));
}

// $PLEXUS_DOMAIN set to `value` (unset with nullptr) for one test, then as it was.
class DomainEnvironment {
 public:
  explicit DomainEnvironment(const char* value) {
    if (const char* saved = std::getenv("PLEXUS_DOMAIN")) saved_ = saved;
    if (value != nullptr) {
      setenv("PLEXUS_DOMAIN", value, 1);
    } else {
      unsetenv("PLEXUS_DOMAIN");
    }
  }
  ~DomainEnvironment() {
    if (saved_) {
      setenv("PLEXUS_DOMAIN", saved_->c_str(), 1);
    } else {
      unsetenv("PLEXUS_DOMAIN");
    }
  }

 private:
  std::optional<std::string> saved_;
};

ParsedArguments WithDomain(const char* domain) {
  ParsedArguments arguments;
  if (domain != nullptr) arguments.values["domain"] = {domain};
  return arguments;
}

// `plexus run` and the DDS tools resolve the domain by one rule (docs/tools.md).
TEST(ResolveDomainId, CommandLineThenTheGraphThenTheEnvironmentThenZero) {
  DomainEnvironment environment("12");
  EXPECT_EQ(*ResolveDomainId(WithDomain("5"), 9), 5);
  EXPECT_EQ(*ResolveDomainId(WithDomain(nullptr), 9), 9);
  EXPECT_EQ(*ResolveDomainId(WithDomain(nullptr)), 12);
  DomainEnvironment unset(nullptr);
  EXPECT_EQ(*ResolveDomainId(WithDomain(nullptr)), 0);
}

TEST(ResolveDomainId, NamesTheBadValueAndWhereItCameFrom) {
  DomainEnvironment environment("seven");
  // A domain given elsewhere leaves the environment unread.
  EXPECT_TRUE(ResolveDomainId(WithDomain("5")).ok());
  EXPECT_TRUE(ResolveDomainId(WithDomain(nullptr), 9).ok());
  const auto from_environment = ResolveDomainId(WithDomain(nullptr));
  EXPECT_EQ(from_environment.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(from_environment.message(), "PLEXUS_DOMAIN must be an integer, not \"seven\"");
  EXPECT_EQ(ResolveDomainId(WithDomain("five")).message(),
            "--domain needs an integer, not \"five\"");
  EXPECT_EQ(ResolveDomainId(WithDomain("233")).message(),
            "DDS domain id 233 is out of range [0, 232]");
  EXPECT_EQ(ResolveDomainId(WithDomain("-1")).message(),
            "DDS domain id -1 is out of range [0, 232]");
  EXPECT_EQ(*ResolveDomainId(WithDomain("232")), 232);
}

// Scripts depend on these numbers (docs/tools.md, "Common options and exit codes").
TEST(ExitCodes, AreTheDocumentedNumbers) {
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitFailed, 1);
  EXPECT_EQ(kExitDdsError, 2);
  EXPECT_EQ(kExitBadArguments, 3);
}

}  // namespace
}  // namespace plexus::cli
