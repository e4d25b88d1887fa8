// The plexus_hand plugin: every component type of plugins/hand, registered in one place.
#include "plexus/plugin.h"

#include "hand/joint_angles/joint_angles.h"
#include "hand/simulated_hand/simulated_hand.h"

PLEXUS_PLUGIN("plexus_hand", "0.1.0") {
  using namespace plexus::hand;
  plugin.Add<JointAngles>(
      "hand/JointAngles",
      "the twelve joint angles from the eleven orientations: swing-twist, ZYX for the index");
  plugin.Add<SimulatedHand>(
      "hand/SimulatedHand",
      "simulated pneumatic hand: 12 bellows DOF, pressure loops, gravity by placement, 11 IMUs");
}
