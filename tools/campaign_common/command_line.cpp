#include "command_line.h"

#include <exception>
#include <iostream>
#include <sstream>

#include "log_service.h"

namespace plexus::campaign {

std::optional<std::vector<double>> ParseNumbers(const std::string& text) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    const std::optional<double> value = cli::ParseDouble(item);
    if (!value) return std::nullopt;
    values.push_back(*value);
  }
  return values;
}

CommandLine::CommandLine(const char* tool, int argc, char** argv,
                         const std::vector<cli::OptionSpec>& options, const char* usage,
                         const char* description)
    : tool_(tool) {
  const Result<cli::ParsedArguments> parsed =
      cli::ParseArguments(std::vector<std::string>(argv + 1, argv + argc), options);
  if (!parsed.ok()) {
    finished_ = Bad(parsed.message());
    return;
  }
  parsed_ = *parsed;
  if (parsed_.help) {
    std::cout << cli::FormatHelp(usage, description, options);
    finished_ = cli::kExitOk;
  } else if (!parsed_.positionals.empty()) {
    finished_ = Bad("takes no positional arguments");
  }
}

void CommandLine::Real(const char* name, double& into) {
  const std::optional<std::string> text = Value(name);
  if (!text) return;
  const std::optional<double> value = cli::ParseDouble(*text);
  if (value) {
    into = *value;
  } else {
    Reject(name);
  }
}

void CommandLine::Numbers(const char* name, std::vector<double>& into) {
  const std::optional<std::string> text = Value(name);
  if (!text) return;
  const std::optional<std::vector<double>> values = ParseNumbers(*text);
  if (values) {
    into = *values;
  } else {
    Reject(name);
  }
}

void CommandLine::Reject(const char* name) {
  if (!invalid_) invalid_ = std::string("--") + name + " " + *Value(name) + " is not valid";
}

std::optional<int> CommandLine::Invalid() const {
  if (!invalid_) return std::nullopt;
  return Bad(*invalid_);
}

int CommandLine::Bad(const std::string& why) const {
  std::cerr << tool_ << ": " << why << "\n";
  return cli::kExitBadArguments;
}

int RunWithPlugins(const char* tool, const std::function<int(internal::PluginCatalog&)>& work) {
  internal::PluginCatalog catalog;
  catalog.LoadAll();
  internal::LogService::SetMinimumLevel(LogLevel::kWarn);
  internal::LogService::Start();
  std::optional<int> code;
  std::string failure;
  try {
    code = work(catalog);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  internal::LogService::Stop();
  if (code) return *code;
  std::cerr << tool << ": " << failure << "\n";
  return cli::kExitFailed;
}

}  // namespace plexus::campaign
