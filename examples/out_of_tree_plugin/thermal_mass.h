// File: thermal_mass.h
//
// example/ThermalMass: a body of heat capacity C heated by "power" and losing heat to ambient air
// through a thermal resistance R:  C dT/dt = power - (T - ambient) / R. Publishes the plugin's own
// IDL type, example::msg::Temperature. README.md gives ports and parameters.
#pragma once

#include "example/msg/thermal.h"
#include "plexus/component.h"
#include "plexus/msg/signals.h"

namespace example {

class ThermalMass final : public plexus::Component {
 public:
  ThermalMass();

  plexus::Status Activate() override;
  plexus::StepResult Step(const plexus::StepContext& context) override;

 private:
  const double& ambient_;
  const double& thermal_resistance_;
  const double& heat_capacity_;
  plexus::Input<plexus::msg::Scalar>& power_;
  plexus::Output<msg::Temperature>& temperature_;
  double celsius_ = 0.0;
  bool started_ = false;
};

}  // namespace example
