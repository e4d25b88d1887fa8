// The graph check: everything that can be known before anything runs, reported all at once,
// each problem with file:line, the parties involved and the valid choices.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "graph/component_schema.h"
#include "graph/graph_spec.h"

namespace plexus::graph {

struct Endpoint {
  std::string component;
  std::string port;
};

struct ResolvedTopic {
  std::string name;
  const TypeSupport* type = nullptr;
  QosSpec qos;
  bool exported = true;
  std::optional<Endpoint> writer;  // empty: fed from outside the process (DDS), or nothing
  std::vector<Endpoint> readers;
};

struct ResolvedComponent {
  const ComponentSpec* spec = nullptr;
  const ComponentSchema* schema = nullptr;
  // One value per schema parameter, in schema order (defaults filled in).
  std::vector<ParameterValue> parameter_values;
  // 0 for an input-triggered component.
  double rate_hz = 0.0;
};

struct ResolvedGraph {
  // In data-dependency order: every writer before its feedthrough readers; ties keep graph order.
  std::vector<ResolvedComponent> components;
  std::vector<ResolvedTopic> topics;  // sorted by name
};

struct ValidationResult {
  std::optional<ResolvedGraph> graph;  // set only when errors is empty
  std::vector<Diagnostic> errors;
};

// `graph` must outlive the result (it points into it). `available_cpus` are the CPUs the
// executor may be pinned to: this process's, unless a test checks a graph for another machine.
ValidationResult ValidateGraph(const GraphSpec& graph, const ComponentCatalog& catalog,
                               const std::vector<int>& available_cpus = AvailableCpus());

// Human-readable resolved graph, as `plexus check` prints it.
std::string DescribeResolvedGraph(const GraphSpec& graph, const ResolvedGraph& resolved);

}  // namespace plexus::graph
