<!-- The hand campaign's tracking runs (tools/hand_campaign/README.md): tracking.xml (the true
     joint angles as the estimate) with a recorder of the lower ring phalanx's reference, angle and
     setpoint for the figures (Figs. 5-6). The campaign runs the tracking_*.test.xml cases on it.
     Run: plexus run configs/hand/campaign_tracking.xml --sim --duration 6 --output-dir out/t -->
<graph name="hand_campaign_tracking">
  <include file="tracking.xml"/>
  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="hand/reference/ring_lower"/>
    <input port="in" topic="hand/joint_angles"/>
    <input port="in" topic="hand/setpoints"/>
  </component>
</graph>
