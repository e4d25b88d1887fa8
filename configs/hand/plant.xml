<!-- The simulated hand (hand/SimulatedHand, plugins/hand/simulated_hand/README.md), included by
     every simulated graph here: the paper's placement 1 (flat, back up; hand.placement: palm_down,
     upright, on_edge), 1 kHz. Its setpoints come on hand/setpoints (the controller's
     ChamberPressures) or per DOF on hand/setpoint/<dof> (Scalar, Pa gauge, overriding the first
     once it has a sample): open-loop graphs write the latter. Out: each sensor's IMU sample on
     hand/imu/<sensor> and its true orientation on hand/truth/<sensor> at 100 Hz, the true joint
     angles on hand/true_joint_angles and the measured pressures on hand/pressures at 1 kHz.
     hand.silent_sensor (a sensor or all), silent_start and silent_duration silence IMU outputs. -->
<graph name="hand_plant">
  <component name="hand" type="hand/SimulatedHand" rate="1000">
    <param name="placement" value="palm_down"/>
    <input port="setpoints" topic="hand/setpoints"/>
    <input port="setpoint_thumb_swivel" topic="hand/setpoint/thumb_swivel"/>
    <input port="setpoint_thumb_lower" topic="hand/setpoint/thumb_lower"/>
    <input port="setpoint_thumb_upper" topic="hand/setpoint/thumb_upper"/>
    <input port="setpoint_index_swivel" topic="hand/setpoint/index_swivel"/>
    <input port="setpoint_index_lower" topic="hand/setpoint/index_lower"/>
    <input port="setpoint_index_upper" topic="hand/setpoint/index_upper"/>
    <input port="setpoint_middle_lower" topic="hand/setpoint/middle_lower"/>
    <input port="setpoint_middle_upper" topic="hand/setpoint/middle_upper"/>
    <input port="setpoint_ring_lower" topic="hand/setpoint/ring_lower"/>
    <input port="setpoint_ring_upper" topic="hand/setpoint/ring_upper"/>
    <input port="setpoint_little_lower" topic="hand/setpoint/little_lower"/>
    <input port="setpoint_little_upper" topic="hand/setpoint/little_upper"/>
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
