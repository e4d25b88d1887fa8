<!-- The whole hand in lockstep with the estimator in the loop: the simulated hand (plant.xml,
     1 kHz), its eleven IMUs through the five orientation/FingerMekf and hand/JointAngles
     (estimators.xml, on hand/joint_angles), hand/TrackingControl on that estimate
     (tracking_controller.xml, 100 Hz; the upper thumb phalanx on feedforward alone), the twelve
     references (references.xml: the swivels held at 0.3 rad, every bend at 0.6 rad, and here the
     lower ring phalanx stepping by 20 deg at 2 s) and the interlock (safety.xml: a silent estimate
     or IMU vents every chamber). The truth stays on hand/true_joint_angles and hand/truth/<sensor>
     for the tests.
     Run: plexus run configs/hand/closed_loop.xml --sim --duration 10 --no-dds --output-dir out/h
     Tested by closed_loop_*.test.xml. -->
<graph name="hand_closed_loop">
  <include file="plant.xml"/>
  <include file="estimators.xml"/>
  <include file="tracking_controller.xml"/>
  <include file="references.xml">
    <set param="ring_lower_reference.amplitude" value="0.349066"/>
    <set param="ring_lower_reference.start_time" value="2"/>
  </include>
  <include file="safety.xml"/>
</graph>
