// Reading system files (format: docs/deployment.md, "System files and plexus launch") into a
// SystemSpec, with the graph loader's XML reader, so that every mistake is reported the same way:
// file:line, unknown elements and attributes with the valid ones and a "did you mean", missing or
// empty attributes, duplicate names with both lines, a machine no <machine> declares, a graph file
// that does not exist. Nothing throws.
#pragma once

#include <string>
#include <vector>

#include "launch/system_spec.h"

namespace plexus::launch {

struct LoadedSystem {
  SystemSpec system;
  // Every problem found; nothing runs unless this is empty.
  std::vector<Diagnostic> errors;
};

LoadedSystem LoadSystemFile(const std::string& path);
// The same for text in memory; `file_name` is used in diagnostics and to resolve graph paths.
LoadedSystem LoadSystemText(const std::string& text, const std::string& file_name);

// Whether `text` is XML whose root element is <system> (so `plexus check` reads it as a system
// file rather than a graph).
bool IsSystemText(const std::string& text);

}  // namespace plexus::launch
