// One component as the host (and the test harness) drives it: the lifecycle state machine, the
// parameter values, the port connections and the step statistics. The only place that calls a
// component's lifecycle methods, so that every driver of components follows the same contract,
// and the boundary around plugin code: no exception escapes it, and every fault is recorded with
// the call, the time and the reason (plexus/component.h, "What the host guarantees").
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "log_service.h"
#include "plexus/component.h"
#include "plexus/result.h"
#include "plexus/topic_buffer.h"
#include "step_record.h"

namespace plexus::internal {

// The host's code names the SDK's lifecycle states from here too.
using plexus::LifecycleState;
using plexus::LifecycleStateName;

// The calls the host makes into plugin code, as fault reports name them.
enum class ComponentCall {
  kConstructor,
  kCheckParameters,
  kConfigure,
  kActivate,
  kStep,
  kDeactivate,
  kCleanup
};
const char* ComponentCallName(ComponentCall call);  // "Step()"

// Why a component is in FAULT. Written once, by the thread that faulted it, before the state
// becomes kFault (release); read by whoever saw kFault (acquire).
struct FaultReport {
  ComponentCall call = ComponentCall::kStep;
  bool during_run = false;  // faulted while the executor ran (graph time below is meaningful)
  TimeNs graph_time_ns = 0;
  // "threw std::runtime_error: no device", "returned StepResult::kError; it logged: ...".
  char reason[384] = {};
};

// Step statistics, written by the executor thread, read by the diagnostics thread.
struct StepStatistics {
  std::atomic<std::uint64_t> step_count{0};
  std::atomic<std::uint64_t> last_step_ns{0};
  std::atomic<std::uint64_t> max_step_ns{0};
  std::atomic<std::uint64_t> overruns{0};
  // Steps that took longer than the component's budget (wall-clock runs only).
  std::atomic<std::uint64_t> over_budget{0};
};

// The text of the exception being handled, for a catch (...) block: "std::runtime_error: what",
// "an exception of type int". May allocate (the exception already did).
std::string DescribeCurrentException();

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
  LifecycleState state() const { return state_.load(std::memory_order_acquire); }
  StepStatistics& statistics() { return statistics_; }
  const StepStatistics& statistics() const { return statistics_; }

  // Before Configure(): parameter values (checked by the caller against the schema's type and
  // range; an enum's choice is checked here too, since its typed value needs one) and port
  // connections.
  Status SetParameter(const std::string& parameter, const ParameterValue& value);
  Status Connect(const std::string& port, TopicBuffer* topic);

  // The component's own parameter checks (Component::CheckParameters), for `plexus check`;
  // an exception becomes an error. Does not change the state.
  Status CheckParameters() const;
  // The resources it claims (Component::Claims()), for the graph check; an exception becomes an
  // error.
  Result<std::vector<Claim>> Claims() const;

  // Lifecycle transitions; a call in the wrong state or a failing call returns an error naming
  // the component and its type, and a failing call moves the component to kFault. Configure()
  // runs CheckParameters() first.
  Status Configure(const ConfigureContext& context);
  Status Activate();
  // The executor's start time, so that fault reports say how far into the run they came.
  void SetRunStart(TimeNs start_ns) { run_start_ns_ = start_ns; }
  // Runs Step() and marks the inputs' samples as seen. Real-time safe. An exception or kError
  // faults the component (the safe values are written and the fault is logged); the result is
  // then kError. The caller times the step (the executor shares one clock read between
  // consecutive steps) and reports it below.
  //
  // With WatchSteps(record), the step the executor put into `record` ends there when the call
  // returns, unless the watchdog gave up on it first (StepRecord::EndStep): then the calling
  // thread never returns, since the host has gone on without it.
  StepResult Step(const StepContext& context);
  void WatchSteps(StepRecord* record) { step_record_ = record; }
  // Inline: the executor calls it after every step, from another library.
  void RecordStepDuration(std::uint64_t duration_ns) {
    statistics_.last_step_ns.store(duration_ns, std::memory_order_relaxed);
    if (duration_ns > statistics_.max_step_ns.load(std::memory_order_relaxed)) {
      statistics_.max_step_ns.store(duration_ns, std::memory_order_relaxed);
    }
  }
  // Steps since the latest activation: StepContext::step_index of the next step.
  std::uint64_t steps_since_activation() const {
    return statistics_.step_count.load(std::memory_order_relaxed) - steps_before_activation_;
  }
  // Whether a required input's topic lost its DDS source (IsSourceLost()): then the component
  // is held, not stepped; entering and leaving the hold are logged, and entering writes the safe
  // values. Call before each step that is due. Real-time safe.
  bool UpdateHold(TimeNs now_ns);
  bool held() const { return held_.load(std::memory_order_relaxed); }
  // The input that holds the component, "port (topic)"; empty when not held. Executor thread.
  const char* held_by() const { return held_by_; }

  // Active or faulted -> inactive: Deactivate(), then the declared safe values are written. An
  // exception from Deactivate() faults the component; the safe values are written anyway.
  void Deactivate();
  // Inactive or faulted -> unconfigured.
  void Cleanup();

  // The watchdog's verdict on a step that does not return, from the watchdog's thread while the
  // step still runs: records the fault and moves to kFault. The step's thread, if the step ever
  // returns, then stops for good (it may not touch the graph again, which the host has shut
  // down without it). Writes nothing: the caller publishes the safe values over DDS.
  void FaultFromWatchdog(TimeNs graph_time_ns, const char* reason);
  // The step that was running when the watchdog gave up still holds this component.
  bool abandoned() const { return abandoned_.load(std::memory_order_acquire); }

  // The fault, once state() is kFault; nullptr otherwise (a component made faulty by a wrong
  // call order has none).
  const FaultReport* fault() const;
  // "component "pid" (std/Pid) faulted in Step() 3.250 s into the run: threw ...".
  std::string DescribeFault() const;

  // "component "pid" (std/Pid)"
  std::string Describe() const;
  // The outputs written with a declared safe value, comma-separated ("command, valve").
  const std::string& safe_outputs() const { return safe_outputs_; }

 private:
  // Ends the step in step_record_ (WatchSteps), or never returns if the watchdog gave up on it.
  void EndWatchedStep();
  Status Refuse(const char* call, LifecycleState required) const;
  // Runs `call_body` with the component's log lines captured; false when it threw: `thrown`
  // then says what ("threw std::runtime_error: ...") and the fault is recorded.
  template <typename Body>
  bool Guarded(ComponentCall call, Body&& call_body, std::string& thrown);
  // Records the first fault; later ones are logged by their callers but do not replace it.
  void RecordFault(ComponentCall call, bool during_run, TimeNs graph_time_ns, const char* reason);
  void WriteSafeValues();
  void LogFault() const;

  std::shared_ptr<void> library_;  // first member: destroyed last
  std::unique_ptr<Component> component_;
  std::atomic<LifecycleState> state_{LifecycleState::kUnconfigured};
  StepStatistics statistics_;
  // Configure() / Activate() were called (even if they failed): Cleanup() / Deactivate() are
  // owed, so that a component can release what a failed call acquired.
  bool configure_called_ = false;
  bool activate_called_ = false;
  std::uint64_t steps_before_activation_ = 0;
  TimeNs run_start_ns_ = 0;
  // Every input, AnyInputs members included; collected at activation so that a step need not
  // walk the port list. The required ones are the ones that can hold the component.
  std::vector<InputBase*> inputs_;
  std::vector<InputBase*> required_inputs_;
  std::atomic<bool> held_{false};
  char held_by_[192] = {};
  std::string safe_outputs_;
  std::string outputs_without_safe_value_;
  // The component's last warning or error line during the current call.
  mutable LogCapture capture_;
  std::atomic<bool> fault_claimed_{
      false};                           // one thread writes fault_ (the step's or the watchdog's)
  std::atomic<bool> has_fault_{false};  // fault_ is written
  FaultReport fault_;
  std::atomic<bool> abandoned_{false};
  StepRecord* step_record_ = nullptr;
  Logger host_log_{"host"};
};

}  // namespace plexus::internal
