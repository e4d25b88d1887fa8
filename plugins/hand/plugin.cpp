// The plexus_hand plugin: every component type of plugins/hand, registered in one place.
#include "plexus/plugin.h"

#include "hand/bno055/bno055_uart_component.h"

PLEXUS_PLUGIN("plexus_hand", "0.1.0") {
  using namespace plexus::hand;
  plugin.Add<Bno055Uart>("hand/Bno055Uart",
                         "One Bosch BNO055 on a serial port (its UART): samples, its fusion "
                         "quaternion and calibration status, link health");
}
