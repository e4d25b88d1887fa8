<!-- The hand's eleven BNO055 in NDOF behind the simulated hand's sensors (hand/SimulatedBno055,
     plugins/hand/bno055/README.md): each chip samples the true motion on hand/imu/<sensor> (the
     simulated hand's IMU samples with its noise and bias set to zero, as simulated_bno.xml does)
     with its own noise and bias at 100 Hz and gives what the host reads from it: hand/bno/<sensor>
     (offset-compensated, quantised data, the magnetometer at 20 Hz, CALIB_STAT) and
     hand/bno_fusion/<sensor> (its fusion quaternion, stamped as the truth). One component per chip,
     with hand/Bno055Uart's ports, so that a graph swaps one for a real chip. Included by
     simulated_bno.xml. -->
<graph name="hand_simulated_sensors">
  <component name="bno_palm" type="hand/SimulatedBno055">
    <param name="sensor" value="palm"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/palm"/>
    <output port="imu" topic="hand/bno/palm"/>
    <output port="fusion" topic="hand/bno_fusion/palm"/>
  </component>
  <component name="bno_thumb_base" type="hand/SimulatedBno055">
    <param name="sensor" value="thumb_base"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/thumb_base"/>
    <output port="imu" topic="hand/bno/thumb_base"/>
    <output port="fusion" topic="hand/bno_fusion/thumb_base"/>
  </component>
  <component name="bno_thumb_lower" type="hand/SimulatedBno055">
    <param name="sensor" value="thumb_lower"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/thumb_lower"/>
    <output port="imu" topic="hand/bno/thumb_lower"/>
    <output port="fusion" topic="hand/bno_fusion/thumb_lower"/>
  </component>
  <component name="bno_index_lower" type="hand/SimulatedBno055">
    <param name="sensor" value="index_lower"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/index_lower"/>
    <output port="imu" topic="hand/bno/index_lower"/>
    <output port="fusion" topic="hand/bno_fusion/index_lower"/>
  </component>
  <component name="bno_index_upper" type="hand/SimulatedBno055">
    <param name="sensor" value="index_upper"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/index_upper"/>
    <output port="imu" topic="hand/bno/index_upper"/>
    <output port="fusion" topic="hand/bno_fusion/index_upper"/>
  </component>
  <component name="bno_middle_lower" type="hand/SimulatedBno055">
    <param name="sensor" value="middle_lower"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/middle_lower"/>
    <output port="imu" topic="hand/bno/middle_lower"/>
    <output port="fusion" topic="hand/bno_fusion/middle_lower"/>
  </component>
  <component name="bno_middle_upper" type="hand/SimulatedBno055">
    <param name="sensor" value="middle_upper"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/middle_upper"/>
    <output port="imu" topic="hand/bno/middle_upper"/>
    <output port="fusion" topic="hand/bno_fusion/middle_upper"/>
  </component>
  <component name="bno_ring_lower" type="hand/SimulatedBno055">
    <param name="sensor" value="ring_lower"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/ring_lower"/>
    <output port="imu" topic="hand/bno/ring_lower"/>
    <output port="fusion" topic="hand/bno_fusion/ring_lower"/>
  </component>
  <component name="bno_ring_upper" type="hand/SimulatedBno055">
    <param name="sensor" value="ring_upper"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/ring_upper"/>
    <output port="imu" topic="hand/bno/ring_upper"/>
    <output port="fusion" topic="hand/bno_fusion/ring_upper"/>
  </component>
  <component name="bno_little_lower" type="hand/SimulatedBno055">
    <param name="sensor" value="little_lower"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/little_lower"/>
    <output port="imu" topic="hand/bno/little_lower"/>
    <output port="fusion" topic="hand/bno_fusion/little_lower"/>
  </component>
  <component name="bno_little_upper" type="hand/SimulatedBno055">
    <param name="sensor" value="little_upper"/>
    <param name="start_delay" value="1"/>
    <input port="motion" topic="hand/imu/little_upper"/>
    <output port="imu" topic="hand/bno/little_upper"/>
    <output port="fusion" topic="hand/bno_fusion/little_upper"/>
  </component>
</graph>
