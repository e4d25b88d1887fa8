// The plexus_hand plugin: every component type of plugins/hand, registered in one place.
#include "plexus/plugin.h"

#include "hand/bno055/bno055_uart_component.h"
#include "hand/bno055/simulated_bno055.h"
#include "hand/joint_angles/joint_angles.h"
#include "hand/sensor_hub/sensor_hub.h"
#include "hand/simulated_hand/simulated_hand.h"
#include "hand/tracking_control/tracking_control.h"
#include "hand/valve_terminal/valve_terminal.h"

PLEXUS_PLUGIN("plexus_hand", "0.1.0") {
  using namespace plexus::hand;
  plugin.Add<JointAngles>(
      "hand/JointAngles",
      "the twelve joint angles from the eleven orientations: swing-twist, ZYX for the index");
  plugin.Add<SimulatedHand>(
      "hand/SimulatedHand",
      "simulated pneumatic hand: 12 bellows DOF, pressure loops, gravity by placement, 11 IMUs");
  plugin.Add<ValveTerminal>(
      "hand/ValveTerminal",
      "The hand's valve terminal over UDP (PTP v1): 12 pressure setpoints out, measured "
      "pressures in, watchdogs on both sides");
  plugin.Add<SensorHub>("hand/SensorHub",
                        "The hand's eleven BNO055 behind the sensor hub (HHP v1) over serial or "
                        "UDP: raw samples, fusion orientations, per-sensor faults");
  plugin.Add<Bno055Uart>("hand/Bno055Uart",
                         "One Bosch BNO055 on a serial port (its UART): samples, its fusion "
                         "quaternion and calibration status, link health");
  plugin.Add<TrackingControl>(
      "hand/TrackingControl",
      "The hand's decentralised 2-DOF tracking control: per DOF a fitted angle-pressure "
      "feedforward plus std/Pid's law, saturated, with anti-windup");
  plugin.Add<SimulatedBno055>("hand/SimulatedBno055",
                              "One simulated BNO055 in NDOF behind a simulated sensor, in "
                              "lockstep: the register model's data and fusion quaternion");
}
