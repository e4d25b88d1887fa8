<!-- The hand's estimation on the simulated hand in open loop: simulated_hand.xml (plant.xml,
     placement palm_down, and its 0.5 bar step on the upper middle phalanx at 0.5 s), the
     estimators of estimators.xml (five orientation/FingerMekf, hand/JointAngles), and each
     sensor's error against the simulated truth (orientation/OrientationError, rad, on
     hand/error/<sensor>). Seven chambers besides follow sines of 0.2 to 0.6 bar at 0.3 to
     0.6 Hz, both swivels among them, so that every kind of DOF moves.
     Run: plexus run configs/hand/estimation.xml --sim --duration 20 --output-dir out/hand
     Tested by estimation.test.xml and estimation_disturbance.test.xml. -->
<graph name="hand_estimation">
  <include file="simulated_hand.xml"/>
  <component name="thumb_swivel_setpoint" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="40000"/>
    <param name="amplitude" value="20000"/>
    <param name="frequency" value="0.4"/>
    <param name="phase" value="0.0"/>
    <output port="y" topic="hand/setpoint/thumb_swivel"/>
  </component>
  <component name="thumb_lower_setpoint" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="40000"/>
    <param name="amplitude" value="25000"/>
    <param name="frequency" value="0.5"/>
    <param name="phase" value="0.5"/>
    <output port="y" topic="hand/setpoint/thumb_lower"/>
  </component>
  <component name="index_swivel_setpoint" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="40000"/>
    <param name="amplitude" value="30000"/>
    <param name="frequency" value="0.3"/>
    <param name="phase" value="1.0"/>
    <output port="y" topic="hand/setpoint/index_swivel"/>
  </component>
  <component name="index_lower_setpoint" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="40000"/>
    <param name="amplitude" value="20000"/>
    <param name="frequency" value="0.4"/>
    <param name="phase" value="1.5"/>
    <output port="y" topic="hand/setpoint/index_lower"/>
  </component>
  <component name="index_upper_setpoint" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="40000"/>
    <param name="amplitude" value="25000"/>
    <param name="frequency" value="0.6"/>
    <param name="phase" value="2.0"/>
    <output port="y" topic="hand/setpoint/index_upper"/>
  </component>
  <component name="ring_lower_setpoint" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="40000"/>
    <param name="amplitude" value="30000"/>
    <param name="frequency" value="0.35"/>
    <param name="phase" value="2.5"/>
    <output port="y" topic="hand/setpoint/ring_lower"/>
  </component>
  <component name="little_upper_setpoint" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="40000"/>
    <param name="amplitude" value="20000"/>
    <param name="frequency" value="0.55"/>
    <param name="phase" value="3.0"/>
    <output port="y" topic="hand/setpoint/little_upper"/>
  </component>
  <include file="estimators.xml"/>
  <component name="palm_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/palm"/>
    <input port="reference" topic="hand/truth/palm"/>
    <output port="total" topic="hand/error/palm"/>
  </component>
  <component name="thumb_base_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/thumb_base"/>
    <input port="reference" topic="hand/truth/thumb_base"/>
    <output port="total" topic="hand/error/thumb_base"/>
  </component>
  <component name="thumb_lower_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/thumb_lower"/>
    <input port="reference" topic="hand/truth/thumb_lower"/>
    <output port="total" topic="hand/error/thumb_lower"/>
  </component>
  <component name="index_lower_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/index_lower"/>
    <input port="reference" topic="hand/truth/index_lower"/>
    <output port="total" topic="hand/error/index_lower"/>
  </component>
  <component name="index_upper_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/index_upper"/>
    <input port="reference" topic="hand/truth/index_upper"/>
    <output port="total" topic="hand/error/index_upper"/>
  </component>
  <component name="middle_lower_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/middle_lower"/>
    <input port="reference" topic="hand/truth/middle_lower"/>
    <output port="total" topic="hand/error/middle_lower"/>
  </component>
  <component name="middle_upper_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/middle_upper"/>
    <input port="reference" topic="hand/truth/middle_upper"/>
    <output port="total" topic="hand/error/middle_upper"/>
  </component>
  <component name="ring_lower_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/ring_lower"/>
    <input port="reference" topic="hand/truth/ring_lower"/>
    <output port="total" topic="hand/error/ring_lower"/>
  </component>
  <component name="ring_upper_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/ring_upper"/>
    <input port="reference" topic="hand/truth/ring_upper"/>
    <output port="total" topic="hand/error/ring_upper"/>
  </component>
  <component name="little_lower_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/little_lower"/>
    <input port="reference" topic="hand/truth/little_lower"/>
    <output port="total" topic="hand/error/little_lower"/>
  </component>
  <component name="little_upper_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/estimate/little_upper"/>
    <input port="reference" topic="hand/truth/little_upper"/>
    <output port="total" topic="hand/error/little_upper"/>
  </component>
  <!-- Zero, the reference against which estimation.test.xml takes each error's mean. -->
  <component name="zero" type="std/SignalSource" rate="100">
    <param name="amplitude" value="0"/>
    <output port="y" topic="hand/zero"/>
  </component>
</graph>
