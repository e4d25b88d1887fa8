<!-- The simulated hand with its eleven simulated BNO055 (the paper's "BNO" baseline): the hand of
     simulated_hand.xml with ideal IMU samples (its noise and bias at zero: the true motion), the
     chips of simulated_sensors.xml behind them, and each chip's fusion quaternion against the
     sensor's true orientation (orientation/OrientationError: total, inclination and heading
     error, rad, on hand/bno_error/<sensor>, hand/bno_inclination_error/<sensor> and
     hand/bno_heading_error/<sensor>). The upper middle phalanx follows a 0.5 Hz sine of 0 ... 1 bar
     from 0.5 s (about 0 ... 1.5 rad of flexion); every other sensor is at rest. "zero" is the
     reference the tests measure the errors against.
     Run: plexus run configs/hand/simulated_bno.xml --sim --duration 20 --output-dir out/hand_bno
     Tested by simulated_bno.test.xml. -->
<graph name="hand_simulated_bno">
  <include file="simulated_hand.xml">
    <set param="hand.gyro_noise" value="0"/>
    <set param="hand.accel_noise" value="0"/>
    <set param="hand.magnetometer_noise" value="0"/>
    <set param="hand.gyro_bias" value="0"/>
    <set param="hand.accel_bias" value="0"/>
    <set param="middle_upper_setpoint.waveform" value="sine"/>
    <set param="middle_upper_setpoint.offset" value="50000"/>
    <set param="middle_upper_setpoint.frequency" value="0.5"/>
    <set param="middle_upper_setpoint.phase" value="-1.5707963267948966"/>
  </include>
  <include file="simulated_sensors.xml"/>
  <component name="bno_error_palm" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/palm"/>
    <input port="reference" topic="hand/truth/palm"/>
    <output port="total" topic="hand/bno_error/palm"/>
    <output port="inclination" topic="hand/bno_inclination_error/palm"/>
    <output port="heading" topic="hand/bno_heading_error/palm"/>
  </component>
  <component name="bno_error_thumb_base" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/thumb_base"/>
    <input port="reference" topic="hand/truth/thumb_base"/>
    <output port="total" topic="hand/bno_error/thumb_base"/>
    <output port="inclination" topic="hand/bno_inclination_error/thumb_base"/>
    <output port="heading" topic="hand/bno_heading_error/thumb_base"/>
  </component>
  <component name="bno_error_thumb_lower" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/thumb_lower"/>
    <input port="reference" topic="hand/truth/thumb_lower"/>
    <output port="total" topic="hand/bno_error/thumb_lower"/>
    <output port="inclination" topic="hand/bno_inclination_error/thumb_lower"/>
    <output port="heading" topic="hand/bno_heading_error/thumb_lower"/>
  </component>
  <component name="bno_error_index_lower" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/index_lower"/>
    <input port="reference" topic="hand/truth/index_lower"/>
    <output port="total" topic="hand/bno_error/index_lower"/>
    <output port="inclination" topic="hand/bno_inclination_error/index_lower"/>
    <output port="heading" topic="hand/bno_heading_error/index_lower"/>
  </component>
  <component name="bno_error_index_upper" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/index_upper"/>
    <input port="reference" topic="hand/truth/index_upper"/>
    <output port="total" topic="hand/bno_error/index_upper"/>
    <output port="inclination" topic="hand/bno_inclination_error/index_upper"/>
    <output port="heading" topic="hand/bno_heading_error/index_upper"/>
  </component>
  <component name="bno_error_middle_lower" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/middle_lower"/>
    <input port="reference" topic="hand/truth/middle_lower"/>
    <output port="total" topic="hand/bno_error/middle_lower"/>
    <output port="inclination" topic="hand/bno_inclination_error/middle_lower"/>
    <output port="heading" topic="hand/bno_heading_error/middle_lower"/>
  </component>
  <component name="bno_error_middle_upper" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/middle_upper"/>
    <input port="reference" topic="hand/truth/middle_upper"/>
    <output port="total" topic="hand/bno_error/middle_upper"/>
    <output port="inclination" topic="hand/bno_inclination_error/middle_upper"/>
    <output port="heading" topic="hand/bno_heading_error/middle_upper"/>
  </component>
  <component name="bno_error_ring_lower" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/ring_lower"/>
    <input port="reference" topic="hand/truth/ring_lower"/>
    <output port="total" topic="hand/bno_error/ring_lower"/>
    <output port="inclination" topic="hand/bno_inclination_error/ring_lower"/>
    <output port="heading" topic="hand/bno_heading_error/ring_lower"/>
  </component>
  <component name="bno_error_ring_upper" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/ring_upper"/>
    <input port="reference" topic="hand/truth/ring_upper"/>
    <output port="total" topic="hand/bno_error/ring_upper"/>
    <output port="inclination" topic="hand/bno_inclination_error/ring_upper"/>
    <output port="heading" topic="hand/bno_heading_error/ring_upper"/>
  </component>
  <component name="bno_error_little_lower" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/little_lower"/>
    <input port="reference" topic="hand/truth/little_lower"/>
    <output port="total" topic="hand/bno_error/little_lower"/>
    <output port="inclination" topic="hand/bno_inclination_error/little_lower"/>
    <output port="heading" topic="hand/bno_heading_error/little_lower"/>
  </component>
  <component name="bno_error_little_upper" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/little_upper"/>
    <input port="reference" topic="hand/truth/little_upper"/>
    <output port="total" topic="hand/bno_error/little_upper"/>
    <output port="inclination" topic="hand/bno_inclination_error/little_upper"/>
    <output port="heading" topic="hand/bno_heading_error/little_upper"/>
  </component>
  <component name="zero" type="std/SignalSource" rate="1">
    <param name="amplitude" value="0"/>
    <output port="y" topic="zero"/>
  </component>
</graph>
