// The plexus_neck plugin: every component type of plugins/neck, registered in one place.
#include "plexus/plugin.h"

#include "neck/imu_link/imu_link.h"

PLEXUS_PLUGIN("plexus_neck", "0.1.0") {
  using namespace plexus::neck;
  plugin.Add<ImuLink>("neck/ImuLink",
                      "The neck's MPU-9250 on an Arduino over serial: legacy polling or a raw "
                      "9-axis stream");
}
