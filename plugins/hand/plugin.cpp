// The plexus_hand plugin: every component type of plugins/hand, registered in one place.
#include "plexus/plugin.h"

#include "hand/sensor_hub/sensor_hub.h"

PLEXUS_PLUGIN("plexus_hand", "0.1.0") {
  using namespace plexus::hand;
  plugin.Add<SensorHub>("hand/SensorHub",
                        "The hand's eleven BNO055 behind the sensor hub (HHP v1) over serial or "
                        "UDP: raw samples, fusion orientations, per-sensor faults");
}
