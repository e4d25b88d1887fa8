// The plexus_pneunet plugin: every component type of plugins/pneunet, registered in one place.
#include "plexus/plugin.h"

#include "pneunet/actuator/actuator.h"
#include "pneunet/flex_calibration/flex_calibration.h"
#include "pneunet/rig_driver/rig_driver.h"

PLEXUS_PLUGIN("plexus_pneunet", "0.1.0") {
  using namespace plexus::pneunet;
  plugin.Add<Actuator>("pneunet/Actuator",
                       "Simulated PneuNet: PWM valve, pressure, bending 0-90 deg, flex sensor");
  plugin.Add<FlexCalibration>("pneunet/FlexCalibration",
                              "Flex sensor resistance to bending angle through a measured table");
  plugin.Add<RigDriver>("pneunet/RigDriver",
                        "The rig's Arduino Mega over serial: flex sensor in, valve duty out");
}
