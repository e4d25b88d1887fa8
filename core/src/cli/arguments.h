// Command-line parsing shared by every plexus verb, so they all follow one set of conventions:
// `--flag`, `--option VALUE` or `--option=VALUE`, short aliases (`-n 5`; not `-n5`), repeatable
// options, positionals, `--help`, and `--` ending the options. A lone `-`, and a `-` with a
// digit that no option declares as its alias (`-2`, `-1.5`), are positionals.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plexus/result.h"

namespace plexus::cli {

// Exit codes of every verb (docs/tools.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;    // the run or check failed (component fault, bad graph)
inline constexpr int kExitDdsError = 2;  // DDS could not be set up
inline constexpr int kExitBadArguments = 3;

// The one mapping from a failure to the exit code of the verb it ends: kInvalidArgument is
// kExitBadArguments, kUnavailable kExitDdsError, any other failure kExitFailed.
int ExitCodeFor(const Status& status);

struct OptionSpec {
  std::string name;        // without dashes: "duration"
  std::string value_name;  // empty: a flag without a value
  std::string help;
  bool repeatable = false;
  char short_name = '\0';  // '\0': none; else `-n 5` is `--count 5` (ros2 style: -n, -o, -v)
};

struct ParsedArguments {
  std::map<std::string, std::vector<std::string>> values;  // option -> values (flags: {""})
  std::vector<std::string> positionals;
  bool help = false;

  bool Has(const std::string& option) const { return values.count(option) != 0; }
  std::optional<std::string> Value(const std::string& option) const;  // the last one
  const std::vector<std::string>& All(const std::string& option) const;
};

// Parses `arguments` against `options`; kInvalidArgument (one sentence naming the offending
// argument) on an unknown option or a missing value.
Result<ParsedArguments> ParseArguments(const std::vector<std::string>& arguments,
                                       const std::vector<OptionSpec>& options);

// Shell completion (cli/completion.cpp) reads a verb's options from the very table the verb
// parses with: while an OptionCapture exists, ParseArguments copies its table there and fails
// (kFailedPrecondition), so the verb returns before it does anything.
class OptionCapture {
 public:
  OptionCapture();
  ~OptionCapture();
  OptionCapture(const OptionCapture&) = delete;
  OptionCapture& operator=(const OptionCapture&) = delete;

  // The table of the last ParseArguments call; nullopt if there was none.
  const std::optional<std::vector<OptionSpec>>& options() const { return options_; }
  // ParseArguments' part.
  void Capture(const std::vector<OptionSpec>& options) { options_ = options; }

 private:
  std::optional<std::vector<OptionSpec>> options_;
};

// "Usage: plexus run GRAPH [options]\n\n<description>\n\nOptions:\n  --sim ..."
std::string FormatHelp(const std::string& usage, const std::string& description,
                       const std::vector<OptionSpec>& options);

// Strict numeric conversions for option values; nullopt on anything but a whole number.
std::optional<double> ParseDouble(const std::string& text);
std::optional<long long> ParseInteger(const std::string& text);

// The DDS domain a verb joins: --domain, else `default_domain` (a graph's own), else
// $PLEXUS_DOMAIN, else 0; kInvalidArgument naming a value that is not an integer in [0, 232].
Result<int> ResolveDomainId(const ParsedArguments& arguments,
                            std::optional<int> default_domain = std::nullopt);

}  // namespace plexus::cli
