// A system file loaded and checked with every graph it names, for the verbs that take one
// (`plexus check`, `launch`, `security create-enclaves`); cli/launch_command.cpp.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "launch/system_check.h"
#include "launch/system_xml.h"
#include "runtime/plugin_loader.h"

namespace plexus::cli {

struct Checked {
  launch::LoadedSystem loaded;
  launch::CheckedSystem checked;
};

// Loads and checks `path` with every graph; prints every problem; false if there was any. The
// plugins are the search path's, `plugins` and those the processes' --plugin arguments name;
// `domain` (--domain) replaces the system's.
bool LoadAndCheckSystem(const std::string& path, const std::vector<std::string>& plugins,
                        std::optional<int> domain, internal::PluginCatalog& catalog,
                        Checked& result);

}  // namespace plexus::cli
