// What the campaign tools' mains (tools/pneunet_campaign, tools/neck_campaign) share: their
// command line (cli/arguments.h's conventions, --help, numbers and comma-separated lists of
// numbers read into the campaign's settings, "TOOL: --NAME VALUE is not valid" for the first bad
// one) and the run itself (the plugins loaded, component logs at warnings only, an exception's
// message on stderr).
//
// Example:
//   CommandLine line("pneunet_campaign", argc, argv, options, usage, description);
//   if (const std::optional<int> done = line.Finished()) return *done;  // --help, a bad argument
//   line.Integer("trials", settings.trials);
//   line.Numbers("frequencies", settings.frequencies_hz);
//   if (const std::optional<int> bad = line.Invalid()) return *bad;
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli/arguments.h"
#include "runtime/plugin_loader.h"

namespace plexus::campaign {

// "1,2.5,3" as numbers; none when an item is not a number.
std::optional<std::vector<double>> ParseNumbers(const std::string& text);

class CommandLine {
 public:
  // Parses argv (without argv[0]) against `options`, which take no positionals.
  CommandLine(const char* tool, int argc, char** argv, const std::vector<cli::OptionSpec>& options,
              const char* usage, const char* description);

  // The exit code to leave with now: after printing the help (kExitOk) or a parse error
  // (kExitBadArguments); none to go on.
  std::optional<int> Finished() const { return finished_; }
  std::optional<std::string> Value(const std::string& name) const { return parsed_.Value(name); }

  // Each reads option `name`, when given, into `into`; a value that is not valid (not a number,
  // out of [min, max] or of the target type's range) leaves `into` and is remembered.
  void Real(const char* name, double& into);
  void Numbers(const char* name, std::vector<double>& into);
  template <typename T>
  void Integer(const char* name, T& into, T min = std::numeric_limits<T>::lowest(),
               T max = std::numeric_limits<T>::max()) {
    const std::optional<std::string> text = Value(name);
    if (!text) return;
    const std::optional<long long> value = cli::ParseInteger(*text);
    // Out of the target's range is as wrong as not a number (--trials 4294967297 is not 1).
    if (value && std::in_range<T>(*value) && static_cast<T>(*value) >= min &&
        static_cast<T>(*value) <= max) {
      into = static_cast<T>(*value);
    } else {
      Reject(name);
    }
  }
  // After the reads: kExitBadArguments, once the first option read with a value that is not valid
  // is named on stderr; none when all were valid.
  std::optional<int> Invalid() const;
  // Prints "TOOL: why" on stderr; returns kExitBadArguments.
  int Bad(const std::string& why) const;

 private:
  void Reject(const char* name);

  std::string tool_;
  cli::ParsedArguments parsed_;
  std::optional<int> finished_;
  std::optional<std::string> invalid_;  // the first option read with a value that is not valid
};

// Loads every plugin, runs work(catalog) with the log service at warnings (the tools' progress
// lines are their output: component logs only when something went wrong) and stops the log
// service; an exception out of `work` is "TOOL: what" on stderr and kExitFailed. Returns what
// `work` returns otherwise.
int RunWithPlugins(const char* tool, const std::function<int(internal::PluginCatalog&)>& work);

}  // namespace plexus::campaign
