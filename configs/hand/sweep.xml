<!-- The quasi-static pressure sweep that plexus_hand_fit (tools/hand_fit) runs on the simulated
     hand to fit hand/TrackingControl's feedforward: the tool drives one DOF's setpoint topic
     hand/setpoint/<dof> as a staircase up and down (every other chamber at 0) and samples
     hand/true_joint_angles at the end of each hold. Nothing drives the setpoints in the file
     itself: run it through the tool. -->
<graph name="hand_sweep">
  <include file="plant.xml"/>
</graph>
