<!-- The hand campaign's closed-loop tracking runs (tools/hand_campaign/README.md): closed_loop.xml
     (the estimator in the loop) with a recorder of the lower ring phalanx's reference, its
     estimated and true joint angles and the setpoints, for the figures; the other DOF held as
     references.xml holds them. The campaign runs the
     tracking_*.test.xml cases on it (the components they set keep their names here) and measures
     the true angle.
     Run: plexus run configs/hand/campaign_closed_loop.xml --sim --duration 6 --output-dir out/c -->
<graph name="hand_campaign_closed_loop">
  <!-- The lower ring phalanx's step as tracking.xml's (from 0.45 rad at 1 s), which the cases'
       bounds and targets assume. -->
  <include file="closed_loop.xml">
    <set param="ring_lower_reference.offset" value="0.45"/>
    <set param="ring_lower_reference.start_time" value="1"/>
  </include>
  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="hand/reference/ring_lower"/>
    <input port="in" topic="hand/joint_angles"/>
    <input port="in" topic="hand/true_joint_angles"/>
    <input port="in" topic="hand/setpoints"/>
  </component>
</graph>
