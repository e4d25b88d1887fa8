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

// Fills `sample` (whose host and component names are set) with `instance`'s state, statistics,
// hold and fault at graph time `now_ns`. Allocates nothing but the fault's text, once.
void FillDiagnostics(const ComponentInstance& instance, TimeNs budget_ns, TimeNs now_ns,
                     plexus::msg::ComponentDiagnostics& sample);
// A sample for `instance` with its identity filled in.
plexus::msg::ComponentDiagnostics DiagnosticsSampleFor(const ComponentInstance& instance,
                                                       const std::string& host_name);

class DiagnosticsPublisher final : public Component {
 public:
  // `budgets_ns[i]` is the step budget of `watched[i]`.
  DiagnosticsPublisher(std::vector<const ComponentInstance*> watched,
                       std::vector<TimeNs> budgets_ns, std::string host_name);
  StepResult Step(const StepContext& context) override;

 private:
  std::vector<const ComponentInstance*> watched_;
  std::vector<TimeNs> budgets_ns_;
  std::vector<plexus::msg::ComponentDiagnostics> samples_;  // one per watched, preallocated
  Output<plexus::msg::ComponentDiagnostics>& output_ =
      DeclareOutput<plexus::msg::ComponentDiagnostics>(
          "diagnostics", {.doc = "state and step statistics of every component"});
};

// The host's clock component in a lockstep run with DDS: writes the graph time on kClockTopic
// 100 times per second of graph time.
class ClockPublisher final : public Component {
 public:
  explicit ClockPublisher(double real_time_factor);
  StepResult Step(const StepContext& context) override;

 private:
  plexus::msg::Clock sample_;
  Output<plexus::msg::Clock>& output_ =
      DeclareOutput<plexus::msg::Clock>("clock", {.doc = "the graph time"});
};

}  // namespace plexus::internal
