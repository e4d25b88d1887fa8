<!-- The simulated hand in open loop (hand/SimulatedHand, plugins/hand/simulated_hand/README.md):
     a step of 0.5 bar at 0.5 s on the upper middle phalanx's chamber, every other chamber at 0,
     the hand in the paper's placement 1 (flat, back up; hand.placement: palm_down, upright,
     on_edge). Every sensor's IMU sample and true orientation at 100 Hz, the true joint angles
     and the measured pressures at 1 kHz.
     Run: plexus run configs/hand/simulated_hand.xml --sim --duration 5 --output-dir out/hand
     Tested by simulated_hand.test.xml. -->
<graph name="hand_simulated_hand">
  <component name="middle_upper_setpoint" type="std/SignalSource" rate="1000">
    <param name="waveform" value="step"/>
    <param name="amplitude" value="50000"/>
    <param name="start_time" value="0.5"/>
    <output port="y" topic="hand/setpoint/middle_upper"/>
  </component>
  <component name="hand" type="hand/SimulatedHand" rate="1000">
    <param name="placement" value="palm_down"/>
    <input port="setpoint_middle_upper" topic="hand/setpoint/middle_upper"/>
    <output port="pressures" topic="hand/pressures"/>
    <output port="joint_angles" topic="hand/true_joint_angles"/>
    <output port="imu_palm" topic="hand/imu/palm"/>
    <output port="imu_thumb_base" topic="hand/imu/thumb_base"/>
    <output port="imu_thumb_lower" topic="hand/imu/thumb_lower"/>
    <output port="imu_index_lower" topic="hand/imu/index_lower"/>
    <output port="imu_index_upper" topic="hand/imu/index_upper"/>
    <output port="imu_middle_lower" topic="hand/imu/middle_lower"/>
    <output port="imu_middle_upper" topic="hand/imu/middle_upper"/>
    <output port="imu_ring_lower" topic="hand/imu/ring_lower"/>
    <output port="imu_ring_upper" topic="hand/imu/ring_upper"/>
    <output port="imu_little_lower" topic="hand/imu/little_lower"/>
    <output port="imu_little_upper" topic="hand/imu/little_upper"/>
    <output port="truth_palm" topic="hand/truth/palm"/>
    <output port="truth_thumb_base" topic="hand/truth/thumb_base"/>
    <output port="truth_thumb_lower" topic="hand/truth/thumb_lower"/>
    <output port="truth_index_lower" topic="hand/truth/index_lower"/>
    <output port="truth_index_upper" topic="hand/truth/index_upper"/>
    <output port="truth_middle_lower" topic="hand/truth/middle_lower"/>
    <output port="truth_middle_upper" topic="hand/truth/middle_upper"/>
    <output port="truth_ring_lower" topic="hand/truth/ring_lower"/>
    <output port="truth_ring_upper" topic="hand/truth/ring_upper"/>
    <output port="truth_little_lower" topic="hand/truth/little_lower"/>
    <output port="truth_little_upper" topic="hand/truth/little_upper"/>
  </component>
</graph>
