// One component as the host (and the test harness) drives it: the lifecycle state machine, the
// parameter values, the port connections and the step statistics. The only place that calls a
// component's lifecycle methods, so that every driver of components follows the same contract.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "plexus/component.h"
#include "plexus/internal/topic_buffer.h"

namespace plexus::internal {

enum class LifecycleState { kUnconfigured, kInactive, kActive, kFault };
const char* LifecycleStateName(LifecycleState state);

// Step statistics, written by the executor thread, read by the diagnostics thread.
struct StepStatistics {
  std::atomic<std::uint64_t> step_count{0};
  std::atomic<std::uint64_t> last_step_ns{0};
  std::atomic<std::uint64_t> max_step_ns{0};
  std::atomic<std::uint64_t> overruns{0};
};

class ComponentInstance {
 public:
  // `library` keeps the plugin that made the component loaded for as long as the component
  // lives (it is released after the component is destroyed).
  ComponentInstance(std::shared_ptr<void> library, std::unique_ptr<Component> component,
                    std::string name, std::string type_name);
  ~ComponentInstance();
  ComponentInstance(const ComponentInstance&) = delete;
  ComponentInstance& operator=(const ComponentInstance&) = delete;

  Component& component() { return *component_; }
  const Component& component() const { return *component_; }
  const std::string& name() const { return component_->name(); }
  const std::string& type_name() const { return component_->type_name(); }
  LifecycleState state() const { return state_.load(std::memory_order_relaxed); }
  StepStatistics& statistics() { return statistics_; }
  const StepStatistics& statistics() const { return statistics_; }

  // Before Configure(): parameter values (checked by the caller against the schema's type) and
  // port connections.
  Status SetParameter(const std::string& parameter, const ParameterValue& value);
  Status Connect(const std::string& port, TopicBuffer* topic);

  // Lifecycle transitions; a call in the wrong state or a failing call returns an error naming
  // the component and its type, and a failing call moves the component to kFault.
  Status Configure(const ConfigureContext& context);
  Status Activate();
  // Runs Step() and marks the inputs' samples as seen. Real-time safe. The caller times the step
  // (the executor shares one clock read between consecutive steps) and reports it below.
  StepResult Step(const StepContext& context);
  void RecordStepDuration(std::uint64_t duration_ns);
  // Steps since the latest activation: StepContext::step_index of the next step.
  std::uint64_t steps_since_activation() const {
    return statistics_.step_count.load(std::memory_order_relaxed) - steps_before_activation_;
  }
  // Active or faulted -> inactive: Deactivate(), then the declared safe values are written.
  void Deactivate();
  // Inactive or faulted -> unconfigured.
  void Cleanup();
  // After a step error: writes the safe values and moves to kFault (no further steps).
  void Fault();

  // "component "pid" (std/Pid)"
  std::string Describe() const;

 private:
  Status Refuse(const char* call, const char* required_state) const;
  void WriteSafeValues();

  std::shared_ptr<void> library_;  // first member: destroyed last
  std::unique_ptr<Component> component_;
  std::atomic<LifecycleState> state_{LifecycleState::kUnconfigured};
  StepStatistics statistics_;
  // Configure() / Activate() were called (even if they failed): Cleanup() / Deactivate() are
  // owed, so that a component can release what a failed call acquired.
  bool configure_called_ = false;
  bool activate_called_ = false;
  std::uint64_t steps_before_activation_ = 0;
  // Every input, AnyInputs members included; collected at activation so that a step need not
  // walk the port list.
  std::vector<InputBase*> inputs_;
};

}  // namespace plexus::internal
