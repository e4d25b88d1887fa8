// The plexus_neck plugin: every component type of plugins/neck, registered in one place.
#include "plexus/plugin.h"

#include "neck/tilt/tilt_sensor.h"

PLEXUS_PLUGIN("plexus_neck", "0.1.0") {
  using namespace plexus::neck;
  plugin.Add<TiltSensor>(
      "neck/TiltSensor",
      "The neck's inclination and orientation from its IMU's orientation, with the offsets' "
      "calibration");
}
