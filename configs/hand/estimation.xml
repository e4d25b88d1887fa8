<!-- The hand's estimation on the simulated hand (simulated_hand.xml, placement palm_down): one
     orientation/FingerMekf per finger (the thumb's on the palm, its base and its lower phalanx),
     hand/JointAngles on their eleven estimates, and each sensor's error against the simulated
     truth (orientation/OrientationError, rad). Besides simulated_hand.xml's 0.5 bar step on the
     upper middle phalanx, seven chambers follow sines of 0.2 to 0.6 bar at 0.3 to 0.6 Hz, both
     swivels among them, so that every kind of DOF moves. The index finger's filter gives the
     palm's estimate; the other four run the same palm block on the same samples, and their palm
     outputs are left unconnected (plugins/orientation/README.md, "FingerMekf").
     The joint angles' mounting: the palm's board is turned 90 deg about the palm's z, and the
     thumb's base 60 deg about it before its swivel (plugins/hand/simulated_hand/README.md,
     "Geometry").
     Run: plexus run configs/hand/estimation.xml --sim --duration 20 --output-dir out/hand
     Tested by estimation.test.xml. -->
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
  <component name="thumb_mekf" type="orientation/FingerMekf">
    <input port="imu_palm" topic="hand/imu/palm"/>
    <input port="imu_lower" topic="hand/imu/thumb_base"/>
    <input port="imu_upper" topic="hand/imu/thumb_lower"/>
    <output port="estimate_lower" topic="hand/estimate/thumb_base"/>
    <output port="estimate_upper" topic="hand/estimate/thumb_lower"/>
    <output port="diagnostics_lower" topic="hand/diagnostics/thumb_base"/>
    <output port="diagnostics_upper" topic="hand/diagnostics/thumb_lower"/>
    <output port="checks" topic="hand/checks/thumb"/>
  </component>
  <component name="index_mekf" type="orientation/FingerMekf">
    <input port="imu_palm" topic="hand/imu/palm"/>
    <input port="imu_lower" topic="hand/imu/index_lower"/>
    <input port="imu_upper" topic="hand/imu/index_upper"/>
    <output port="estimate_palm" topic="hand/estimate/palm"/>
    <output port="diagnostics_palm" topic="hand/diagnostics/palm"/>
    <output port="estimate_lower" topic="hand/estimate/index_lower"/>
    <output port="estimate_upper" topic="hand/estimate/index_upper"/>
    <output port="diagnostics_lower" topic="hand/diagnostics/index_lower"/>
    <output port="diagnostics_upper" topic="hand/diagnostics/index_upper"/>
    <output port="checks" topic="hand/checks/index"/>
  </component>
  <component name="middle_mekf" type="orientation/FingerMekf">
    <input port="imu_palm" topic="hand/imu/palm"/>
    <input port="imu_lower" topic="hand/imu/middle_lower"/>
    <input port="imu_upper" topic="hand/imu/middle_upper"/>
    <output port="estimate_lower" topic="hand/estimate/middle_lower"/>
    <output port="estimate_upper" topic="hand/estimate/middle_upper"/>
    <output port="diagnostics_lower" topic="hand/diagnostics/middle_lower"/>
    <output port="diagnostics_upper" topic="hand/diagnostics/middle_upper"/>
    <output port="checks" topic="hand/checks/middle"/>
  </component>
  <component name="ring_mekf" type="orientation/FingerMekf">
    <input port="imu_palm" topic="hand/imu/palm"/>
    <input port="imu_lower" topic="hand/imu/ring_lower"/>
    <input port="imu_upper" topic="hand/imu/ring_upper"/>
    <output port="estimate_lower" topic="hand/estimate/ring_lower"/>
    <output port="estimate_upper" topic="hand/estimate/ring_upper"/>
    <output port="diagnostics_lower" topic="hand/diagnostics/ring_lower"/>
    <output port="diagnostics_upper" topic="hand/diagnostics/ring_upper"/>
    <output port="checks" topic="hand/checks/ring"/>
  </component>
  <component name="little_mekf" type="orientation/FingerMekf">
    <input port="imu_palm" topic="hand/imu/palm"/>
    <input port="imu_lower" topic="hand/imu/little_lower"/>
    <input port="imu_upper" topic="hand/imu/little_upper"/>
    <output port="estimate_lower" topic="hand/estimate/little_lower"/>
    <output port="estimate_upper" topic="hand/estimate/little_upper"/>
    <output port="diagnostics_lower" topic="hand/diagnostics/little_lower"/>
    <output port="diagnostics_upper" topic="hand/diagnostics/little_upper"/>
    <output port="checks" topic="hand/checks/little"/>
  </component>
  <component name="joint_angles" type="hand/JointAngles">
    <param name="mounting_palm" value="[0.7071067811865476, 0, 0, -0.7071067811865476]"/>
    <param name="zero_angles_rad" value="[1.0471975511965976, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]"/>
    <input port="estimate_palm" topic="hand/estimate/palm"/>
    <input port="estimate_thumb_base" topic="hand/estimate/thumb_base"/>
    <input port="estimate_thumb_lower" topic="hand/estimate/thumb_lower"/>
    <input port="estimate_index_lower" topic="hand/estimate/index_lower"/>
    <input port="estimate_index_upper" topic="hand/estimate/index_upper"/>
    <input port="estimate_middle_lower" topic="hand/estimate/middle_lower"/>
    <input port="estimate_middle_upper" topic="hand/estimate/middle_upper"/>
    <input port="estimate_ring_lower" topic="hand/estimate/ring_lower"/>
    <input port="estimate_ring_upper" topic="hand/estimate/ring_upper"/>
    <input port="estimate_little_lower" topic="hand/estimate/little_lower"/>
    <input port="estimate_little_upper" topic="hand/estimate/little_upper"/>
    <output port="joint_angles" topic="hand/joint_angles"/>
  </component>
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
