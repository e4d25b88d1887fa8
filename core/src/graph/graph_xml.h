// Reading graph XML files (format: docs/graph-format.md) into a GraphSpec.
#pragma once

#include <string>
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
// that are malformed or name no component of the graph.
void ApplyOverrides(const std::vector<std::string>& overrides, LoadedGraph& loaded);

}  // namespace plexus::graph
