#include "cli/arguments.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace plexus::cli {

namespace {

std::string ValidOptions(const std::vector<OptionSpec>& options) {
  std::string valid;
  for (const OptionSpec& option : options) {
    valid += " --" + option.name;
    if (option.short_name != '\0') valid += std::string(" (-") + option.short_name + ")";
  }
  return valid;
}

OptionCapture* active_capture = nullptr;

}  // namespace

OptionCapture::OptionCapture() { active_capture = this; }
OptionCapture::~OptionCapture() { active_capture = nullptr; }

std::optional<std::string> ParsedArguments::Value(const std::string& option) const {
  auto it = values.find(option);
  if (it == values.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

const std::vector<std::string>& ParsedArguments::All(const std::string& option) const {
  static const std::vector<std::string> kNone;
  auto it = values.find(option);
  return it == values.end() ? kNone : it->second;
}

int ExitCodeFor(const Status& status) {
  switch (status.code()) {
    case StatusCode::kOk:
      return kExitOk;
    case StatusCode::kInvalidArgument:
      return kExitBadArguments;
    case StatusCode::kUnavailable:
      return kExitDdsError;
    default:
      return kExitFailed;
  }
}

Result<ParsedArguments> ParseArguments(const std::vector<std::string>& arguments,
                                       const std::vector<OptionSpec>& options) {
  if (active_capture != nullptr) {
    active_capture->Capture(options);
    return Status::FailedPrecondition("the options were captured for shell completion");
  }
  ParsedArguments parsed;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& argument = arguments[i];
    if (argument == "--") {  // the end of options: the rest are positionals ("-5", "--x")
      parsed.positionals.insert(parsed.positionals.end(), arguments.begin() + i + 1,
                                arguments.end());
      break;
    }
    if (argument == "--help" || argument == "-h") {
      parsed.help = true;
      continue;
    }
    std::string name;
    const bool short_form = argument.size() == 2 && argument[0] == '-' && argument[1] != '-';
    if (short_form) {
      for (const OptionSpec& candidate : options) {
        if (candidate.short_name == argument[1]) name = candidate.name;
      }
    }
    if (short_form && name.empty() && !std::isalpha(static_cast<unsigned char>(argument[1]))) {
      parsed.positionals.push_back(argument);  // "-1": a number
      continue;
    }
    if (short_form) {
      if (name.empty()) {
        return Status::InvalidArgument("unknown option " + argument +
                                       "; valid options:" + ValidOptions(options) + " --help");
      }
    } else if (argument.rfind("--", 0) != 0) {
      parsed.positionals.push_back(argument);
      continue;
    } else {
      name = argument.substr(2);
    }
    std::optional<std::string> inline_value;
    if (const auto equals = name.find('='); equals != std::string::npos) {
      inline_value = name.substr(equals + 1);
      name.resize(equals);
    }
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& candidate : options) {
      if (candidate.name == name) spec = &candidate;
    }
    if (spec == nullptr) {
      return Status::InvalidArgument("unknown option --" + name +
                                     "; valid options:" + ValidOptions(options) + " --help");
    }
    if (!spec->repeatable && parsed.Has(name)) {
      return Status::InvalidArgument("option --" + name + " given twice");
    }
    if (spec->value_name.empty()) {
      if (inline_value) {
        return Status::InvalidArgument("option --" + name + " takes no value");
      }
      parsed.values[name].push_back("");
      continue;
    }
    if (!inline_value) {
      if (i + 1 >= arguments.size()) {
        return Status::InvalidArgument("option --" + name + " needs a value (" + spec->value_name +
                                       ")");
      }
      inline_value = arguments[++i];
    }
    parsed.values[name].push_back(*inline_value);
  }
  return parsed;
}

std::string FormatHelp(const std::string& usage, const std::string& description,
                       const std::vector<OptionSpec>& options) {
  std::string text = "Usage: " + usage + "\n\n" + description + "\n";
  if (!options.empty()) text += "\nOptions:\n";
  for (const OptionSpec& option : options) {
    std::string left = option.short_name != '\0' ? std::string("  -") + option.short_name + ", --"
                                                 : std::string("  --");
    left += option.name;
    if (!option.value_name.empty()) left += " " + option.value_name;
    if (left.size() < 28)
      left.resize(28, ' ');
    else
      left += "\n" + std::string(28, ' ');
    text += left + option.help + (option.repeatable ? " (repeatable)" : "") + "\n";
  }
  text += "  --help                    this text\n";
  return text;
}

std::optional<double> ParseDouble(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> ParseInteger(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return std::nullopt;
  return value;
}

Result<int> ResolveDomainId(const ParsedArguments& arguments, std::optional<int> default_domain) {
  long long domain = default_domain.value_or(0);
  if (auto text = arguments.Value("domain")) {
    const std::optional<long long> parsed = ParseInteger(*text);
    if (!parsed) return Status::InvalidArgument("--domain needs an integer, not \"" + *text + "\"");
    domain = *parsed;
  } else if (default_domain) {
    // The graph's domain wins over the environment, which is then never read.
  } else if (const char* environment = std::getenv("PLEXUS_DOMAIN")) {
    const std::optional<long long> parsed = ParseInteger(environment);
    if (!parsed) {
      return Status::InvalidArgument(std::string("PLEXUS_DOMAIN must be an integer, not \"") +
                                     environment + "\"");
    }
    domain = *parsed;
  }
  if (domain < 0 || domain > 232) {
    return Status::InvalidArgument("DDS domain id " + std::to_string(domain) +
                                   " is out of range [0, 232]");
  }
  return static_cast<int>(domain);
}

}  // namespace plexus::cli
