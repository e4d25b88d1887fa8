// File: std/common/choices.h
//
// An enum parameter as one table of (name, value) pairs, so that the choices a component declares
// and the mapping its Configure() applies cannot drift apart.
//
// Example:
//   enum class Mode { kFast, kSafe };
//   constexpr std::array<Choice<Mode>, 2> kModes{{{"fast", Mode::kFast}, {"safe", Mode::kSafe}}};
//   const std::string& mode_ = DeclareEnum("mode", {.choices = ChoiceNames(kModes), ...});
//   ... in Configure():
//     Mode mode;
//     if (Status s = ResolveChoice("mode", mode_, kModes, mode); !s.ok()) return s;
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "plexus/status.h"

namespace plexus::std_blocks {

template <typename Enum>
struct Choice {
  const char* name;
  Enum value;
};

template <typename Enum, std::size_t kCount>
std::vector<std::string> ChoiceNames(const std::array<Choice<Enum>, kCount>& choices) {
  std::vector<std::string> names;
  names.reserve(kCount);
  for (const Choice<Enum>& choice : choices) names.emplace_back(choice.name);
  return names;
}

// Sets `value` to the choice named `name`. The graph and the harness check enum values against
// the declared choices before Configure(); this refuses anything else that sets them.
template <typename Enum, std::size_t kCount>
Status ResolveChoice(const std::string& parameter, const std::string& name,
                     const std::array<Choice<Enum>, kCount>& choices, Enum& value) {
  std::string valid;
  for (const Choice<Enum>& choice : choices) {
    if (name == choice.name) {
      value = choice.value;
      return Status::Ok();
    }
    valid += valid.empty() ? "" : ", ";
    valid += choice.name;
  }
  return Status::Error(parameter + " \"" + name + "\" is not one of: " + valid);
}

}  // namespace plexus::std_blocks
