#include "component_instance.h"

#include <variant>

#include "component_access.h"

namespace plexus::internal {

const char* LifecycleStateName(LifecycleState state) {
  switch (state) {
    case LifecycleState::kUnconfigured: return "unconfigured";
    case LifecycleState::kInactive: return "inactive";
    case LifecycleState::kActive: return "active";
    case LifecycleState::kFault: return "fault";
  }
  return "?";
}

ComponentInstance::ComponentInstance(std::shared_ptr<void> library,
                                     std::unique_ptr<Component> component, std::string name,
                                     std::string type_name)
    : library_(std::move(library)), component_(std::move(component)) {
  ComponentAccess::SetIdentity(*component_, std::move(name), std::move(type_name));
}

ComponentInstance::~ComponentInstance() {
  // The component's code lives in library_; destroy it while the library is still loaded.
  component_.reset();
}

std::string ComponentInstance::Describe() const {
  return "component \"" + name() + "\" (" + type_name() + ")";
}

Status ComponentInstance::Refuse(const char* call, const char* required_state) const {
  return Status::Error(Describe() + ": " + call + " called in state " +
                       LifecycleStateName(state()) + "; it needs state " + required_state);
}

Status ComponentInstance::SetParameter(const std::string& parameter, const ParameterValue& value) {
  if (state() != LifecycleState::kUnconfigured) return Refuse("SetParameter", "unconfigured");
  const auto& schemas = component_->parameter_schemas();
  for (std::size_t i = 0; i < schemas.size(); ++i) {
    if (schemas[i].name != parameter) continue;
    ParameterValue& slot = ComponentAccess::ParameterSlot(*component_, i);
    if (slot.index() != value.index()) {
      return Status::Error(Describe() + ": parameter \"" + parameter + "\" is of type " +
                           ParameterTypeName(schemas[i].type));
    }
    // Assign within the held alternative so that the reference Declare...() returned stays valid.
    std::visit([&](auto& held) { held = std::get<std::decay_t<decltype(held)>>(value); }, slot);
    return Status::Ok();
  }
  return Status::Error(Describe() + " has no parameter \"" + parameter + "\"");
}

Status ComponentInstance::Connect(const std::string& port_name, TopicBuffer* topic) {
  if (state() != LifecycleState::kUnconfigured) return Refuse("Connect", "unconfigured");
  PortBase* port = component_->FindPort(port_name);
  if (port == nullptr) return Status::Error(Describe() + " has no port \"" + port_name + "\"");
  if (topic != nullptr && !port->schema().any_type &&
      topic->type().name != port->schema().type->name) {
    return Status::Error(Describe() + ": port \"" + port_name + "\" is of type " +
                         std::string(port->schema().type->name) + " but topic \"" +
                         topic->name() + "\" carries " + std::string(topic->type().name));
  }
  PortAccess::Connect(*port, topic);
  return Status::Ok();
}

Status ComponentInstance::Configure(const ConfigureContext& context) {
  if (state() != LifecycleState::kUnconfigured) return Refuse("Configure", "unconfigured");
  configure_called_ = true;
  Status status = component_->Configure(context);
  if (!status.ok()) {
    state_ = LifecycleState::kFault;
    return Status::Error(Describe() + ": configure failed: " + status.message());
  }
  state_ = LifecycleState::kInactive;
  return Status::Ok();
}

Status ComponentInstance::Activate() {
  if (state() != LifecycleState::kInactive) return Refuse("Activate", "inactive");
  inputs_.clear();
  PortAccess::ForEachInput(*component_, [this](InputBase& input) {
    PortAccess::MarkConsumed(input);
    inputs_.push_back(&input);
  });
  steps_before_activation_ = statistics_.step_count.load(std::memory_order_relaxed);
  activate_called_ = true;
  Status status = component_->Activate();
  if (!status.ok()) {
    state_ = LifecycleState::kFault;
    WriteSafeValues();
    return Status::Error(Describe() + ": activate failed: " + status.message());
  }
  state_ = LifecycleState::kActive;
  return Status::Ok();
}

StepResult ComponentInstance::Step(const StepContext& context) {
  if (state() != LifecycleState::kActive) return StepResult::kError;
  const StepResult result = component_->Step(context);
  for (InputBase* input : inputs_) PortAccess::MarkConsumed(*input);
  statistics_.step_count.store(statistics_.step_count.load(std::memory_order_relaxed) + 1,
                               std::memory_order_relaxed);
  if (result == StepResult::kError) Fault();
  return result;
}

void ComponentInstance::RecordStepDuration(std::uint64_t duration_ns) {
  statistics_.last_step_ns.store(duration_ns, std::memory_order_relaxed);
  if (duration_ns > statistics_.max_step_ns.load(std::memory_order_relaxed)) {
    statistics_.max_step_ns.store(duration_ns, std::memory_order_relaxed);
  }
}

void ComponentInstance::Fault() {
  state_ = LifecycleState::kFault;
  WriteSafeValues();
}

void ComponentInstance::Deactivate() {
  if (!activate_called_) return;
  activate_called_ = false;
  component_->Deactivate();
  WriteSafeValues();
  if (state() == LifecycleState::kActive) state_ = LifecycleState::kInactive;
}

void ComponentInstance::Cleanup() {
  if (activate_called_) Deactivate();
  if (!configure_called_) return;
  configure_called_ = false;
  component_->Cleanup();
  if (state() == LifecycleState::kInactive) state_ = LifecycleState::kUnconfigured;
}

void ComponentInstance::WriteSafeValues() {
  for (const auto& port : component_->ports()) {
    if (port->schema().direction == PortDirection::kOutput && port->schema().has_safe_value) {
      PortAccess::WriteSafeValue(static_cast<OutputBase&>(*port));
    }
  }
}

}  // namespace plexus::internal
