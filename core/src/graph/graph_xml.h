// Reading graph XML files (format: docs/graph-format.md) into a GraphSpec.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "graph/graph_spec.h"

namespace plexus::graph {

struct LoadedGraph {
  GraphSpec graph;
  // Every problem found, each with file:line; the graph is unusable unless this is empty.
  std::vector<Diagnostic> errors;
};

// Loads `path` and its <include>s. Malformed XML, unknown elements or attributes, missing
// attributes, unreadable or recursive includes are all reported, not thrown.
LoadedGraph LoadGraphFile(const std::string& path);
// The same for XML text in memory; `file_name` is used in diagnostics and to resolve includes.
LoadedGraph LoadGraphText(const std::string& text, const std::string& file_name);

// Applies command-line overrides "component.param=value" (the last one wins) and reports those
// that are malformed or name no component of the graph, at `where` (a system file's <arg>).
void ApplyOverrides(const std::vector<std::string>& overrides, LoadedGraph& loaded,
                    const SourceLocation& where = {kCommandLine, 0});
// One override from elsewhere (a test file's <set>): sets `component`'s `parameter` after every
// setting so far; a component the graph lacks is reported at `where` as "<what>: no component
// ...", listing the graph's components.
void ApplyOverride(const std::string& component, const std::string& parameter,
                   const std::string& value, const SourceLocation& where, const std::string& what,
                   LoadedGraph& loaded);

// "plant.gain" -> {"plant", "gain"}; nullopt without a '.' inside. Component names hold no '.',
// parameter names may.
std::optional<std::pair<std::string, std::string>> SplitQualifiedParameter(std::string_view text);

}  // namespace plexus::graph
