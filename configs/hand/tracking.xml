<!-- The hand's tracking control on the TRUE joint angles, in lockstep
     (plugins/hand/tracking_control/README.md): hand/TrackingControl (100 Hz, its fitted
     feedforward the include tracking_controller.xml, which plexus_hand_fit writes) behind the
     simulated hand (placement palm_down, 1 kHz), the estimators left out, so that the
     tracking_*.test.xml files measure the controller alone. The reference: a 20 deg step of the
     lower ring phalanx (the paper's r_1, Figs. 5-6) from 0.45 rad at 1 s; the other DOF have
     none and stay vented. The tests replace it.
     The hand is its own component here, not plant.xml: the controller reads hand/joint_angles,
     which plant.xml leaves to the estimators (its truth goes to hand/true_joint_angles), and a
     graph file binds a port only where the component is defined. closed_loop.xml is the same
     loop through the estimators.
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
