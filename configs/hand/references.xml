<!-- The twelve joint-angle references (included by closed_loop.xml): one std/SignalSource per
     DOF at the controller's 100 Hz on hand/reference/<dof> (rad), each a step from `offset` by
     `amplitude` at `start_time` (or any other waveform: --set <dof>_reference.waveform=sine).
     By default the hand holds a pose: the swivels at 0.3 rad, every bend at 0.6 rad (each within
     its fitted table: tracking_controller.xml), from 0 s. -->
<graph name="hand_references">
  <component name="thumb_swivel_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.3"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/thumb_swivel"/>
  </component>
  <component name="thumb_lower_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.6"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/thumb_lower"/>
  </component>
  <component name="thumb_upper_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.6"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/thumb_upper"/>
  </component>
  <component name="index_swivel_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.3"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/index_swivel"/>
  </component>
  <component name="index_lower_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.6"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/index_lower"/>
  </component>
  <component name="index_upper_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.6"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/index_upper"/>
  </component>
  <component name="middle_lower_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.6"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/middle_lower"/>
  </component>
  <component name="middle_upper_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.6"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/middle_upper"/>
  </component>
  <component name="ring_lower_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.6"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/ring_lower"/>
  </component>
  <component name="ring_upper_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.6"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/ring_upper"/>
  </component>
  <component name="little_lower_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.6"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/little_lower"/>
  </component>
  <component name="little_upper_reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0.6"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/reference/little_upper"/>
  </component>
</graph>
