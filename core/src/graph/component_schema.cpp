#include "graph/component_schema.h"

namespace plexus::graph {

ComponentSchema ComponentSchema::Of(const Component& component, std::string description,
                                    std::string plugin_file) {
  ComponentSchema schema{.type_name = component.type_name(),
                         .description = std::move(description),
                         .plugin_file = std::move(plugin_file),
                         .trigger = component.trigger(),
                         .parameters = component.parameter_schemas()};
  schema.ports.reserve(component.ports().size());
  for (const auto& port : component.ports()) schema.ports.push_back(port->schema());
  return schema;
}

const PortSchema* ComponentSchema::FindPort(std::string_view name) const {
  for (const auto& port : ports) {
    if (port.name == name) return &port;
  }
  return nullptr;
}

const ParameterSchema* ComponentSchema::FindParameter(std::string_view name) const {
  for (const auto& parameter : parameters) {
    if (parameter.name == name) return &parameter;
  }
  return nullptr;
}

}  // namespace plexus::graph
