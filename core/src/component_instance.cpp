#include "component_instance.h"

#include <cxxabi.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <typeinfo>
#include <variant>

#include "component_access.h"

namespace plexus::internal {

const char* ComponentCallName(ComponentCall call) {
  switch (call) {
    case ComponentCall::kConstructor:
      return "its constructor";
    case ComponentCall::kCheckParameters:
      return "CheckParameters()";
    case ComponentCall::kConfigure:
      return "Configure()";
    case ComponentCall::kActivate:
      return "Activate()";
    case ComponentCall::kStep:
      return "Step()";
    case ComponentCall::kDeactivate:
      return "Deactivate()";
    case ComponentCall::kCleanup:
      return "Cleanup()";
  }
  return "?";
}

std::string DescribeCurrentException() {
  const std::type_info* type = abi::__cxa_current_exception_type();
  std::string type_name = "an unknown type";
  if (type != nullptr) {
    int status = 0;
    char* demangled = abi::__cxa_demangle(type->name(), nullptr, nullptr, &status);
    type_name = status == 0 && demangled != nullptr ? demangled : type->name();
    std::free(demangled);
  }
  try {
    throw;
  } catch (const std::exception& exception) {
    return type_name + ": " + exception.what();
  } catch (...) {
    return "an exception of type " + type_name;
  }
}

ComponentInstance::ComponentInstance(std::shared_ptr<void> library,
                                     std::unique_ptr<Component> component, std::string name,
                                     std::string type_name)
    : library_(std::move(library)), component_(std::move(component)) {
  ComponentAccess::SetIdentity(*component_, std::move(name), std::move(type_name));
  for (const auto& port : component_->ports()) {
    if (port->schema().direction != PortDirection::kOutput) continue;
    std::string& list = port->schema().has_safe_value ? safe_outputs_ : outputs_without_safe_value_;
    list += (list.empty() ? "" : ", ") + port->name();
  }
}

ComponentInstance::~ComponentInstance() {
  // The component's code lives in library_; destroy it while the library is still loaded. A
  // destructor that throws is one more fault of plugin code: say so and go on.
  try {
    component_.reset();
  } catch (...) {
    std::fprintf(stderr, "plexus: the destructor of a component threw %s\n",
                 DescribeCurrentException().c_str());
  }
}

std::string ComponentInstance::Describe() const {
  return "component \"" + name() + "\" (" + type_name() + ")";
}

Status ComponentInstance::Refuse(const char* call, LifecycleState required) const {
  return Status::FailedPrecondition(Describe() + ": " + call + " called in state " +
                                    LifecycleStateName(state()) + "; it needs state " +
                                    LifecycleStateName(required));
}

template <typename Body>
bool ComponentInstance::Guarded(ComponentCall call, Body&& call_body, std::string& thrown) {
  capture_.captured = false;
  LogService::CaptureOnThisThread(&capture_);
  bool returned = true;
  try {
    call_body();
  } catch (...) {
    returned = false;
    thrown = "threw " + DescribeCurrentException();
    RecordFault(call, false, 0, thrown.c_str());
  }
  LogService::CaptureOnThisThread(nullptr);
  return returned;
}

void ComponentInstance::RecordFault(ComponentCall call, bool during_run, TimeNs graph_time_ns,
                                    const char* reason) {
  // The first fault is the one to report: a later one (Deactivate() of a faulted component
  // throwing too) is logged by its caller but does not replace it.
  if (fault_claimed_.exchange(true, std::memory_order_acq_rel)) return;
  fault_.call = call;
  fault_.during_run = during_run;
  fault_.graph_time_ns = graph_time_ns;
  std::snprintf(fault_.reason, sizeof fault_.reason, "%s", reason);
  has_fault_.store(true, std::memory_order_release);
}

const FaultReport* ComponentInstance::fault() const {
  return has_fault_.load(std::memory_order_acquire) ? &fault_ : nullptr;
}

std::string ComponentInstance::DescribeFault() const {
  const FaultReport* report = fault();
  if (report == nullptr) return Describe() + " is in state " + LifecycleStateName(state());
  std::string text = Describe() + " faulted in " + ComponentCallName(report->call);
  if (report->during_run) {
    char when[48];
    std::snprintf(when, sizeof when, " %.3f s into the run",
                  NsToSeconds(report->graph_time_ns - run_start_ns_));
    text += when;
  }
  return text + ": " + report->reason;
}

Status ComponentInstance::SetParameter(const std::string& parameter, const ParameterValue& value) {
  if (state() != LifecycleState::kUnconfigured)
    return Refuse("SetParameter", LifecycleState::kUnconfigured);
  const auto& schemas = component_->parameter_schemas();
  for (std::size_t i = 0; i < schemas.size(); ++i) {
    if (schemas[i].name != parameter) continue;
    ParameterValue& slot = ComponentAccess::ParameterSlot(*component_, i);
    if (slot.index() != value.index()) {
      return Status::InvalidArgument(Describe() + ": parameter \"" + parameter + "\" is of type " +
                                     ParameterTypeName(schemas[i].type));
    }
    if (schemas[i].type == ParameterType::kEnum) {
      const std::vector<std::string>& choices = schemas[i].choices;
      const auto choice = std::find(choices.begin(), choices.end(), std::get<std::string>(value));
      if (choice == choices.end()) {
        std::string valid;
        for (const std::string& name : choices) valid += (valid.empty() ? "" : ", ") + name;
        return Status::InvalidArgument(Describe() + ": parameter \"" + parameter +
                                       "\" has no choice \"" + std::get<std::string>(value) +
                                       "\"; choices: " + valid);
      }
      ComponentAccess::SelectChoice(*component_, i, choice - choices.begin());
    }
    // Assign within the held alternative so that the reference Declare...() returned stays valid.
    std::visit([&](auto& held) { held = std::get<std::decay_t<decltype(held)>>(value); }, slot);
    return Status::Ok();
  }
  return Status::NotFound(Describe() + " has no parameter \"" + parameter + "\"");
}

Status ComponentInstance::Connect(const std::string& port_name, TopicBuffer* topic) {
  if (state() != LifecycleState::kUnconfigured)
    return Refuse("Connect", LifecycleState::kUnconfigured);
  PortBase* port = component_->FindPort(port_name);
  if (port == nullptr) return Status::NotFound(Describe() + " has no port \"" + port_name + "\"");
  if (topic != nullptr && !port->schema().any_type &&
      topic->type().name != port->schema().type->name) {
    return Status::InvalidArgument(Describe() + ": port \"" + port_name + "\" is of type " +
                                   std::string(port->schema().type->name) + " but topic \"" +
                                   topic->name() + "\" carries " + std::string(topic->type().name));
  }
  PortAccess::Connect(*port, topic);
  return Status::Ok();
}

Status ComponentInstance::CheckParameters() const {
  Status status = Status::Ok();
  try {
    status = component_->CheckParameters();
  } catch (...) {
    return Status::Internal("CheckParameters() threw " + DescribeCurrentException());
  }
  return status;
}

Result<std::vector<Claim>> ComponentInstance::Claims() const {
  try {
    return component_->Claims();
  } catch (...) {
    return Status::Internal("Claims() threw " + DescribeCurrentException());
  }
}

Status ComponentInstance::Configure(const ConfigureContext& context) {
  if (state() != LifecycleState::kUnconfigured)
    return Refuse("Configure", LifecycleState::kUnconfigured);
  Status status = CheckParameters();
  if (!status.ok()) {
    RecordFault(ComponentCall::kCheckParameters, false, 0, status.message().c_str());
    state_.store(LifecycleState::kFault, std::memory_order_release);
    return Status(status.code(), Describe() + ": parameters refused: " + status.message());
  }
  configure_called_ = true;
  status = Status::Ok();
  std::string thrown;
  if (!Guarded(
          ComponentCall::kConfigure, [&] { status = component_->Configure(context); }, thrown)) {
    state_.store(LifecycleState::kFault, std::memory_order_release);
    return Status::Internal(Describe() + ": configure failed: Configure() " + thrown);
  }
  if (!status.ok()) {
    RecordFault(ComponentCall::kConfigure, false, 0, status.message().c_str());
    state_.store(LifecycleState::kFault, std::memory_order_release);
    return Status(status.code(), Describe() + ": configure failed: " + status.message());
  }
  state_.store(LifecycleState::kInactive, std::memory_order_release);
  return Status::Ok();
}

Status ComponentInstance::Activate() {
  if (state() != LifecycleState::kInactive) return Refuse("Activate", LifecycleState::kInactive);
  inputs_.clear();
  required_inputs_.clear();
  PortAccess::ForEachInput(*component_, [this](InputBase& input) {
    PortAccess::MarkConsumed(input);
    inputs_.push_back(&input);
    // A recorder (an input of any type) records the rest when one topic goes quiet.
    if (input.schema().required && !input.schema().any_type) required_inputs_.push_back(&input);
  });
  held_.store(false, std::memory_order_relaxed);
  steps_before_activation_ = statistics_.step_count.load(std::memory_order_relaxed);
  activate_called_ = true;
  Status status = Status::Ok();
  std::string thrown;
  const bool returned = Guarded(
      ComponentCall::kActivate, [&] { status = component_->Activate(); }, thrown);
  if (!returned || !status.ok()) {
    if (returned) RecordFault(ComponentCall::kActivate, false, 0, status.message().c_str());
    state_.store(LifecycleState::kFault, std::memory_order_release);
    WriteSafeValues();
    if (!returned) return Status::Internal(Describe() + ": activate failed: Activate() " + thrown);
    return Status(status.code(), Describe() + ": activate failed: " + status.message());
  }
  state_.store(LifecycleState::kActive, std::memory_order_release);
  return Status::Ok();
}

void ComponentInstance::EndWatchedStep() {
  if (step_record_ != nullptr && !step_record_->EndStep()) {
    // The watchdog gave up on this step first and the host goes on without this thread, which
    // may touch nothing of the graph (or of the host, which may be freed) again.
    for (;;) pause();
  }
}

StepResult ComponentInstance::Step(const StepContext& context) {
  if (state() != LifecycleState::kActive) {
    EndWatchedStep();
    return StepResult::kError;
  }
  capture_.captured = false;
  LogService::CaptureOnThisThread(&capture_);
  StepResult result = StepResult::kError;
  bool threw = false;
  std::string thrown;  // the fault path may allocate: the exception already did
  try {
    result = component_->Step(context);
  } catch (...) {
    threw = true;
    thrown = "threw " + DescribeCurrentException();
  }
  LogService::CaptureOnThisThread(nullptr);
  EndWatchedStep();
  if (threw) RecordFault(ComponentCall::kStep, true, context.now_ns, thrown.c_str());
  for (InputBase* input : inputs_) PortAccess::MarkConsumed(*input);
  statistics_.step_count.store(statistics_.step_count.load(std::memory_order_relaxed) + 1,
                               std::memory_order_relaxed);
  if (threw || result == StepResult::kError) {
    if (!threw) {
      char reason[sizeof FaultReport::reason];
      if (capture_.captured) {
        std::snprintf(reason, sizeof reason, "returned StepResult::kError; it logged: %s",
                      capture_.text);
      } else {
        std::snprintf(reason, sizeof reason,
                      "returned StepResult::kError without logging a reason");
      }
      RecordFault(ComponentCall::kStep, true, context.now_ns, reason);
    }
    state_.store(LifecycleState::kFault, std::memory_order_release);
    WriteSafeValues();
    LogFault();
    return StepResult::kError;
  }
  return result;
}

void ComponentInstance::LogFault() const {
  const FaultReport* report = fault();
  if (report == nullptr) return;
  const char* safe =
      safe_outputs_.empty() ? "none (no output declares one)" : safe_outputs_.c_str();
  const char* others_prefix =
      outputs_without_safe_value_.empty() ? "" : "; outputs without one keep their last sample: ";
  host_log_.Error(
      "component \"%s\" (%s) faulted in %s %.3f s into the run: %s; safe values "
      "written: %s%s%s",
      name().c_str(), type_name().c_str(), ComponentCallName(report->call),
      NsToSeconds(report->graph_time_ns - run_start_ns_), report->reason, safe, others_prefix,
      outputs_without_safe_value_.c_str());
}

bool ComponentInstance::UpdateHold(TimeNs now_ns) {
  const InputBase* lost = nullptr;
  for (const InputBase* input : required_inputs_) {
    if (input->IsSourceLost()) {
      lost = input;
      break;
    }
  }
  const bool was_held = held_.load(std::memory_order_relaxed);
  if (lost != nullptr && !was_held) {
    std::snprintf(held_by_, sizeof held_by_, "%s (topic %s)", lost->name().c_str(),
                  lost->topic_name().c_str());
    held_.store(true, std::memory_order_relaxed);
    WriteSafeValues();
    host_log_.Warn(
        "component \"%s\" (%s) held %.3f s into the run: its required input %s lost "
        "its writer or missed its deadline; not stepped until a sample comes, safe "
        "values written: %s",
        name().c_str(), type_name().c_str(), NsToSeconds(now_ns - run_start_ns_), held_by_,
        safe_outputs_.empty() ? "none" : safe_outputs_.c_str());
  } else if (lost == nullptr && was_held) {
    held_.store(false, std::memory_order_relaxed);
    host_log_.Info("component \"%s\" (%s) resumed %.3f s into the run: %s has samples again",
                   name().c_str(), type_name().c_str(), NsToSeconds(now_ns - run_start_ns_),
                   held_by_);
    held_by_[0] = '\0';
  }
  return lost != nullptr;
}

void ComponentInstance::FaultFromWatchdog(TimeNs graph_time_ns, const char* reason) {
  RecordFault(ComponentCall::kStep, true, graph_time_ns, reason);
  abandoned_.store(true, std::memory_order_release);
  state_.store(LifecycleState::kFault, std::memory_order_release);
}

void ComponentInstance::Deactivate() {
  if (!activate_called_ || abandoned()) return;
  activate_called_ = false;
  std::string thrown;
  if (!Guarded(
          ComponentCall::kDeactivate, [&] { component_->Deactivate(); }, thrown)) {
    state_.store(LifecycleState::kFault, std::memory_order_release);
    host_log_.Error("%s: Deactivate() %s; its safe values are written anyway", Describe().c_str(),
                    thrown.c_str());
  }
  WriteSafeValues();
  if (state() == LifecycleState::kActive) {
    state_.store(LifecycleState::kInactive, std::memory_order_release);
  }
}

void ComponentInstance::Cleanup() {
  if (abandoned()) return;
  if (activate_called_) Deactivate();
  if (!configure_called_) return;
  configure_called_ = false;
  std::string thrown;
  if (!Guarded(
          ComponentCall::kCleanup, [&] { component_->Cleanup(); }, thrown)) {
    state_.store(LifecycleState::kFault, std::memory_order_release);
    host_log_.Error("%s: Cleanup() %s", Describe().c_str(), thrown.c_str());
  }
  if (state() == LifecycleState::kInactive) {
    state_.store(LifecycleState::kUnconfigured, std::memory_order_release);
  }
}

void ComponentInstance::WriteSafeValues() {
  for (const auto& port : component_->ports()) {
    if (port->schema().direction == PortDirection::kOutput && port->schema().has_safe_value) {
      PortAccess::WriteSafeValue(static_cast<OutputBase&>(*port));
    }
  }
}

}  // namespace plexus::internal
