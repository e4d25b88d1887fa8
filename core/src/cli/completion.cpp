// `plexus __complete WORD...`: the candidates for the last WORD of a command line, one a line, for
// the bash completion script (cli/plexus-completion.bash), which passes the words after
// "plexus" up to the cursor. Verbs and subverbs come from the verb table (cli/verbs.h), options
// from the table each verb parses with (OptionCapture), and the values from where the verb
// itself would look: component types from the plugin search path, message types from the type
// catalog, topic names from a short discovery on the domain.
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "cli/arguments.h"
#include "cli/commands.h"
#include "cli/tool_options.h"
#include "cli/verbs.h"
#include "launch/system_xml.h"

namespace plexus::cli {

namespace {

// The first positional of these verbs is a topic.
bool TakesATopic(const std::string& verb, const std::string& subverb) {
  if (verb == "record") return true;
  return verb == "topic" && subverb != "list";
}

// The options `verb` (with `subverb`) parses with, read by running it under an OptionCapture
// with its output discarded.
std::vector<OptionSpec> OptionsOf(const Verb& verb, const std::string& subverb) {
  OptionCapture capture;
  std::streambuf* const out = std::cout.rdbuf(nullptr);
  std::streambuf* const err = std::cerr.rdbuf(nullptr);
  verb.run(subverb.empty() ? std::vector<std::string>{} : std::vector<std::string>{subverb});
  std::cout.rdbuf(out);
  std::cerr.rdbuf(err);
  std::cout.clear();
  std::cerr.clear();
  return capture.options().value_or(std::vector<OptionSpec>{});
}

const OptionSpec* FindOption(const std::vector<OptionSpec>& options, const std::string& word) {
  for (const OptionSpec& option : options) {
    if (word == "--" + option.name ||
        (option.short_name != '\0' && word == std::string("-") + option.short_name)) {
      return &option;
    }
  }
  return nullptr;
}

// "text|markdown|json" names the values an option takes; "NAME|PATH" and "N" are placeholders.
std::vector<std::string> ValueChoices(const OptionSpec& option) {
  std::vector<std::string> choices;
  if (option.value_name.find('|') == std::string::npos) return choices;
  for (char c : option.value_name) {
    if (std::isupper(static_cast<unsigned char>(c))) return choices;
  }
  std::stringstream values(option.value_name);
  std::string value;
  while (std::getline(values, value, '|')) choices.push_back(value);
  return choices;
}

std::vector<std::string> ComponentTypes() {
  internal::PluginCatalog catalog;
  catalog.LoadAll();
  return catalog.TypeNames();
}

std::vector<std::string> MessageTypes() {
  internal::PluginCatalog plugins;  // loading them registers their IDL
  plugins.LoadAll();
  auto catalog = monitor::TypeCatalog::Load({});
  return catalog.ok() ? catalog->TypeNames() : std::vector<std::string>{};
}

// The topics discovery finds on the domain of --domain (else $PLEXUS_DOMAIN, else 0) in a second.
std::vector<std::string> TopicNames(const std::vector<std::string>& words) {
  int domain = 0;
  if (const char* environment = std::getenv("PLEXUS_DOMAIN")) {
    domain = static_cast<int>(ParseInteger(environment).value_or(0));
  }
  for (std::size_t i = 0; i + 1 < words.size(); ++i) {
    if (words[i] == "--domain") domain = static_cast<int>(ParseInteger(words[i + 1]).value_or(0));
  }
  auto view = monitor::DomainView::Create({.domain_id = domain});
  if (!view.ok()) return {};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  return (*view)
      ->WaitUntil([](const monitor::DomainSnapshot&) { return false; }, deadline)
      .Topics();
}

// The machines of the system file a `launch` command line names (its first positional).
std::vector<std::string> MachineNames(const std::vector<std::string>& before,
                                      const std::vector<OptionSpec>& options) {
  for (std::size_t i = 1; i < before.size(); ++i) {
    const OptionSpec* option = FindOption(options, before[i]);
    if (option != nullptr && !option->value_name.empty()) {
      ++i;  // its value
    } else if (!before[i].empty() && before[i][0] != '-') {
      std::vector<std::string> names;
      for (const launch::MachineSpec& machine : launch::LoadSystemFile(before[i]).system.machines) {
        names.push_back(machine.name);
      }
      return names;
    }
  }
  return {};
}

std::vector<std::string> Candidates(const std::vector<std::string>& words) {
  const std::vector<std::string> before(words.begin(), words.end() - 1);
  if (before.empty()) {
    std::vector<std::string> verbs = {"--help", "--version"};
    for (const Verb& verb : Verbs()) verbs.push_back(verb.name);
    return verbs;
  }
  const Verb* verb = FindVerb(before[0]);
  if (verb == nullptr) return {};
  if (!verb->subverbs.empty() && before.size() == 1) return verb->subverbs;
  const std::string subverb = verb->subverbs.empty() ? "" : before[1];
  const std::vector<OptionSpec> options = OptionsOf(*verb, subverb);
  // bash splits "--format=json" at '=': the value's option is then two words back.
  std::string previous = before.back();
  if (previous == "=" && before.size() >= 2) previous = before[before.size() - 2];
  if (const OptionSpec* option = FindOption(options, previous);
      option && !option->value_name.empty()) {
    if (verb->name == "launch" && option->name == "machine") return MachineNames(before, options);
    return ValueChoices(*option);
  }
  const std::string& current = words.back();
  if (!current.empty() && current[0] == '-') {
    std::vector<std::string> names = {"--help"};
    for (const OptionSpec& option : options) names.push_back("--" + option.name);
    return names;
  }
  // Only the first positional has candidates: count those before the cursor.
  std::size_t positionals = 0;
  for (std::size_t i = subverb.empty() ? 1 : 2; i < before.size(); ++i) {
    const OptionSpec* option = FindOption(options, before[i]);
    if (option != nullptr && !option->value_name.empty())
      ++i;  // its value
    else if (!before[i].empty() && before[i][0] != '-')
      ++positionals;
  }
  if (positionals > 0) return {};
  if (verb->name == "plugins") return ComponentTypes();
  if (verb->name == "interface" && subverb == "show") return MessageTypes();
  if (TakesATopic(verb->name, subverb)) return TopicNames(words);
  return {};  // the script falls back to file names (GRAPH, FILE)
}

}  // namespace

int CompleteCommand(const std::vector<std::string>& given) {
  if (given.empty()) return kExitBadArguments;
  std::vector<std::string> words = given;
  if (words.back() == "=") words.push_back("");  // "--format=" and the cursor after it
  const std::string& current = words.back();
  for (const std::string& candidate : Candidates(words)) {
    if (candidate.compare(0, current.size(), current) == 0) std::cout << candidate << "\n";
  }
  return kExitOk;
}

}  // namespace plexus::cli
