// The system check: every process' graph loaded (with the --set its arguments give) and
// validated, its errors with the graph's own file:line; each process' arguments checked; and the
// topics between processes, which DDS must match: one writer, the same type on both sides,
// exported by both graphs, and QoS that DDS' request/offered rules accept (reliability, deadline,
// liveliness; durability is volatile on every Plexus endpoint and depth is local to each side).
// A refusal names both sides: the processes, and the graph file:line of each port and <topic>.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "graph/component_schema.h"
#include "graph/graph_xml.h"
#include "graph/validator.h"
#include "launch/system_spec.h"

namespace plexus::launch {

// What the caller (the CLI, which knows `plexus run`'s options) makes of a process' arguments.
struct ProcessArguments {
  std::string problem;                 // empty: none
  std::vector<std::string> overrides;  // the --set values, applied to its graph
  bool dds = true;  // false (--no-dds): its topics stay inside it, none is between processes
};
using ArgumentReader = std::function<ProcessArguments(const std::vector<std::string>& arguments)>;

struct CheckedProcess {
  const ProcessSpec* spec = nullptr;
  graph::LoadedGraph loaded;
  graph::ValidationResult validation;  // points into `loaded`: CheckedProcess never moves
  // What follows `plexus` to run it: run GRAPH [--host H] [--domain N] ARGS...
  std::vector<std::string> run_arguments;
  bool dds = true;
};

struct CheckedSystem {
  std::vector<std::unique_ptr<CheckedProcess>> processes;  // in file order
  std::vector<Diagnostic> errors;                          // sorted: the system file first
};

// `system` must outlive the result.
CheckedSystem CheckSystem(const SystemSpec& system, const graph::ComponentCatalog& catalog,
                          const ArgumentReader& read_arguments);

}  // namespace plexus::launch
