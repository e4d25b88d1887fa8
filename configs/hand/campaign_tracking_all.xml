<!-- The hand campaign's tracking of every DOF at once (tools/hand_campaign/README.md):
     tracking.xml (the true joint angles as the estimate; the controller's channels are
     independent, as the paper's decentralised design assumes) with a reference per DOF: a step
     at 1 s, 20 deg from 0.45 rad for the bending DOF and 10 deg from 0.15 rad for the two
     swivels (their range is about 0.6 rad at 2 bar), the upper thumb phalanx on feedforward alone.
     The campaign turns the references into sines by <set>s. A recorder of the joint angles and
     the references for the figures.
     Run: plexus run configs/hand/campaign_tracking_all.xml --sim --duration 6 --output-dir out/t -->
<graph name="hand_campaign_tracking_all">
  <include file="tracking.xml"/>
  <component name="thumb_swivel_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.15"/>
    <param name="amplitude" value="0.174533"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/thumb_swivel"/>
  </component>
  <component name="thumb_lower_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.45"/>
    <param name="amplitude" value="0.349066"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/thumb_lower"/>
  </component>
  <component name="thumb_upper_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.45"/>
    <param name="amplitude" value="0.349066"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/thumb_upper"/>
  </component>
  <component name="index_swivel_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.15"/>
    <param name="amplitude" value="0.174533"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/index_swivel"/>
  </component>
  <component name="index_lower_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.45"/>
    <param name="amplitude" value="0.349066"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/index_lower"/>
  </component>
  <component name="index_upper_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.45"/>
    <param name="amplitude" value="0.349066"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/index_upper"/>
  </component>
  <component name="middle_lower_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.45"/>
    <param name="amplitude" value="0.349066"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/middle_lower"/>
  </component>
  <component name="middle_upper_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.45"/>
    <param name="amplitude" value="0.349066"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/middle_upper"/>
  </component>
  <component name="ring_upper_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.45"/>
    <param name="amplitude" value="0.349066"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/ring_upper"/>
  </component>
  <component name="little_lower_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.45"/>
    <param name="amplitude" value="0.349066"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/little_lower"/>
  </component>
  <component name="little_upper_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.45"/>
    <param name="amplitude" value="0.349066"/>
    <param name="start_time" value="1"/>
    <output port="y" topic="hand/reference/little_upper"/>
  </component>
  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="hand/joint_angles"/>
    <input port="in" topic="hand/reference/thumb_swivel"/>
    <input port="in" topic="hand/reference/thumb_lower"/>
    <input port="in" topic="hand/reference/thumb_upper"/>
    <input port="in" topic="hand/reference/index_swivel"/>
    <input port="in" topic="hand/reference/index_lower"/>
    <input port="in" topic="hand/reference/index_upper"/>
    <input port="in" topic="hand/reference/middle_lower"/>
    <input port="in" topic="hand/reference/middle_upper"/>
    <input port="in" topic="hand/reference/ring_lower"/>
    <input port="in" topic="hand/reference/ring_upper"/>
    <input port="in" topic="hand/reference/little_lower"/>
    <input port="in" topic="hand/reference/little_upper"/>
  </component>
</graph>
