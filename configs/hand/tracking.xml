<!-- The hand's tracking control in lockstep (plugins/hand/tracking_control/README.md): the
     simulated hand (placement palm_down, 1 kHz) behind hand/TrackingControl (100 Hz), whose
     fitted feedforward is the include tracking_controller.xml (plexus_hand_fit writes it). The
     reference: a 20 deg step of the lower ring phalanx (the paper's r_1, Figs. 5-6) from 0.45 rad
     at 1 s; the other DOF have none and stay vented. The tests (tracking_*.test.xml) replace it.
     The estimate is the simulated hand's true joint angles on hand/joint_angles for now; to close
     the loop through the estimators, bind the hand's joint_angles to hand/true_joint_angles and
     let hand/JointAngles write hand/joint_angles (one remap).
     Run: plexus run configs/hand/tracking.xml --sim --duration 6 --no-dds --output-dir out/t -->
<graph name="hand_tracking">
  <include file="tracking_controller.xml"/>
  <component name="ring_lower_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.45"/>
    <param name="amplitude" value="0.349066"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/ring_lower"/>
  </component>
  <component name="hand" type="hand/SimulatedHand" rate="1000">
    <param name="placement" value="palm_down"/>
    <input port="setpoints" topic="hand/setpoints"/>
    <output port="pressures" topic="hand/pressures"/>
    <output port="joint_angles" topic="hand/joint_angles"/>
  </component>
</graph>
