// The host's own component: once per second of graph time it writes one
// plexus::msg::ComponentDiagnostics per component of the graph on kDiagnosticsTopic. Being a
// component, it runs in the executor like any other, sees the graph clock (so diagnostics are
// deterministic in lockstep) and is exported to DDS by the same path.
#pragma once

#include <string>
#include <vector>

#include "component_instance.h"
#include "plexus/component.h"
#include "plexus/msg/diagnostics.h"

namespace plexus::internal {

class DiagnosticsPublisher final : public Component {
 public:
  DiagnosticsPublisher(std::vector<const ComponentInstance*> watched, std::string host_name);
  StepResult Step(const StepContext& context) override;

 private:
  std::vector<const ComponentInstance*> watched_;
  std::vector<plexus::msg::ComponentDiagnostics> samples_;  // one per watched, preallocated
  Output<plexus::msg::ComponentDiagnostics>& output_ =
      DeclareOutput<plexus::msg::ComponentDiagnostics>(
          "diagnostics", {.doc = "state and step statistics of every component"});
};

}  // namespace plexus::internal
