// The host's side door into Component and ports: what the SDK hides from plugins.
#pragma once

#include <string>

#include "plexus/component.h"

namespace plexus::internal {

class ComponentAccess {
 public:
  static void SetIdentity(Component& component, std::string name, std::string type_name) {
    component.logger_.set_source(name);
    component.name_ = std::move(name);
    component.type_name_ = std::move(type_name);
  }
  static ParameterValue& ParameterSlot(Component& component, std::size_t index) {
    return component.parameter_values_[index];
  }
};

class PortAccess {
 public:
  static void Connect(PortBase& port, TopicBuffer* topic) { port.topic_ = topic; }
  static TopicBuffer* Topic(const PortBase& port) { return port.topic_; }
  // Marks every sample on the input's topic as seen (after a step, and at activation so that
  // samples written before activation do not count as new).
  static void MarkConsumed(InputBase& input) {
    if (input.topic_ != nullptr) input.consumed_ = input.topic_->written();
  }
  static bool WriteSafeValue(OutputBase& output) { return output.WriteSafeValue(); }
};

}  // namespace plexus::internal
