<!-- The hand's interlock (included by closed_loop.xml and hardware.xml): std/Watchdog trips when
     the joint-angle estimate (hand/joint_angles) or any of the eleven IMU topics has been silent
     for `timeout` (0.1 s: ten samples at 100 Hz), after `startup_grace` for the first sample,
     and latches hand/safe, the controller's `safe` input: every chamber vented (its
     pressure_min, 0 Pa gauge) and every channel's law reset, held until a rising edge of
     hand/fault_reset finds every topic fresh again. A silent palm sensor or hub stops the
     estimate (every finger's filter steps on the palm's samples); a silent phalanx sensor
     leaves it running on the gyroscope rule, so its own topic is watched too. The watchdog
     steps before the controller in the tick (its output feeds the controller's input). -->
<graph name="hand_safety">
  <component name="interlock" type="std/Watchdog" rate="100">
    <param name="timeout" value="0.1"/>
    <param name="startup_grace" value="1"/>
    <input port="alive" topic="hand/joint_angles"/>
    <input port="alive" topic="hand/imu/palm"/>
    <input port="alive" topic="hand/imu/thumb_base"/>
    <input port="alive" topic="hand/imu/thumb_lower"/>
    <input port="alive" topic="hand/imu/index_lower"/>
    <input port="alive" topic="hand/imu/index_upper"/>
    <input port="alive" topic="hand/imu/middle_lower"/>
    <input port="alive" topic="hand/imu/middle_upper"/>
    <input port="alive" topic="hand/imu/ring_lower"/>
    <input port="alive" topic="hand/imu/ring_upper"/>
    <input port="alive" topic="hand/imu/little_lower"/>
    <input port="alive" topic="hand/imu/little_upper"/>
    <input port="reset" topic="hand/fault_reset"/>
    <output port="tripped" topic="hand/safe"/>
  </component>
</graph>
