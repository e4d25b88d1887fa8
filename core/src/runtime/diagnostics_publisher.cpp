#include "runtime/diagnostics_publisher.h"

namespace plexus::internal {

namespace {
plexus::msg::ComponentState StateOf(LifecycleState state) {
  switch (state) {
    case LifecycleState::kUnconfigured: return plexus::msg::STATE_UNCONFIGURED;
    case LifecycleState::kInactive: return plexus::msg::STATE_INACTIVE;
    case LifecycleState::kActive: return plexus::msg::STATE_ACTIVE;
    case LifecycleState::kFault: return plexus::msg::STATE_FAULT;
  }
  return plexus::msg::STATE_FAULT;
}
}  // namespace

DiagnosticsPublisher::DiagnosticsPublisher(std::vector<const ComponentInstance*> watched,
                                           std::string host_name)
    : watched_(std::move(watched)), samples_(watched_.size()) {
  SetPeriodicTrigger(1.0);
  for (std::size_t i = 0; i < watched_.size(); ++i) {
    samples_[i].host(host_name);
    samples_[i].component_name(watched_[i]->name());
    samples_[i].component_type(watched_[i]->type_name());
  }
}

StepResult DiagnosticsPublisher::Step(const StepContext& context) {
  for (std::size_t i = 0; i < watched_.size(); ++i) {
    const StepStatistics& statistics = watched_[i]->statistics();
    plexus::msg::ComponentDiagnostics& sample = samples_[i];
    sample.header().stamp_ns(static_cast<std::uint64_t>(context.now_ns));
    sample.state(StateOf(watched_[i]->state()));
    sample.step_count(statistics.step_count.load(std::memory_order_relaxed));
    sample.last_step_ns(statistics.last_step_ns.load(std::memory_order_relaxed));
    sample.max_step_ns(statistics.max_step_ns.load(std::memory_order_relaxed));
    sample.overruns(statistics.overruns.load(std::memory_order_relaxed));
    output_.Write(sample);
  }
  return StepResult::kOk;
}

}  // namespace plexus::internal
