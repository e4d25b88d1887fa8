// The example_thermal plugin: one component type, example/ThermalMass.
#include "plexus/plugin.h"

#include "thermal_mass.h"

PLEXUS_PLUGIN("example_thermal", "0.1.0") {
  plugin.Add<example::ThermalMass>("example/ThermalMass",
                                   "Heated body losing heat to ambient air; publishes Temperature");
}
