#include "thermal_mass.h"

#include <cmath>

namespace example {

ThermalMass::ThermalMass()
    : ambient_(DeclareReal("ambient",
                           {.default_value = 20.0, .unit = "degC", .doc = "air temperature"})),
      thermal_resistance_(DeclareReal(
          "thermal_resistance",
          {.default_value = 0.5, .min = 1e-6, .unit = "K/W", .doc = "between body and air"})),
      heat_capacity_(
          DeclareReal("heat_capacity",
                      {.default_value = 100.0, .min = 1e-6, .unit = "J/K", .doc = "of the body"})),
      // The temperature responds to power only over time, so a loop through here needs no delay.
      power_(DeclareInput<plexus::msg::Scalar>(
          "power", {.doc = "heating power in W", .required = false, .direct_feedthrough = false})),
      temperature_(DeclareOutput<msg::Temperature>("temperature", {.doc = "body temperature"})) {
  SetPeriodicTrigger(10.0);
}

plexus::Status ThermalMass::Activate() {
  started_ = false;
  return plexus::Status::Ok();
}

plexus::StepResult ThermalMass::Step(const plexus::StepContext& context) {
  if (!started_) {
    celsius_ = ambient_;  // the body starts in equilibrium with the air
    started_ = true;
  } else {
    // Exact for the power held over the interval: T approaches ambient + R * power with time
    // constant R * C.
    const double power = power_.HasValue() ? power_.Latest().value() : 0.0;
    const double equilibrium = ambient_ + thermal_resistance_ * power;
    const double fraction =
        -std::expm1(-plexus::NsToSeconds(context.dt_ns) / (thermal_resistance_ * heat_capacity_));
    celsius_ += fraction * (equilibrium - celsius_);
  }
  msg::Temperature temperature;
  temperature.celsius(celsius_);
  temperature_.Write(temperature);
  return plexus::StepResult::kOk;
}

}  // namespace example
