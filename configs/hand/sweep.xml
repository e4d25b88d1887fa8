<!-- The quasi-static pressure sweep that plexus_hand_fit (tools/hand_fit) runs on the simulated
     hand to fit hand/TrackingControl's feedforward: the tool drives one DOF's setpoint topic
     hand/setpoint/<dof> as a staircase up and down (every other chamber at 0) and samples
     hand/true_joint_angles at the end of each hold. Nothing drives the setpoints in the file
     itself: run it through the tool. -->
<graph name="hand_sweep">
  <component name="hand" type="hand/SimulatedHand" rate="1000">
    <param name="placement" value="palm_down"/>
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
    <output port="joint_angles" topic="hand/true_joint_angles"/>
  </component>
</graph>
