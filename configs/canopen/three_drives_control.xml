<!-- The control side of the three-drive CANopen graphs, included by three_drives_sim.xml (with
     simulated drives in the graph), three_drives_udp.xml (drives behind a UDP tunnel) and
     neck_hardware.xml (the real drives): a canopen/Master on the bus (SYNC at 100 Hz), one
     canopen/Cia402Drive per node (ids 1-3, CSP, the neck's units) and a position trajectory each.
     The including file sets the bus of the master and, without its ?options, of each drive.
     Mode: cyclic synchronous position (CSP). The trajectory is computed here and a new set-point
     goes out every SYNC, latched by all three drives at the same SYNC; the drive's own position
     loop follows it. Profile position would start a new trapezoid (0x6081/0x6083, which the
     drive component does not configure) at every set-point: right for point-to-point moves, not
     for a trajectory sampled at 100 Hz.
     Units: Maxon motors with GP32A 3.7:1 gearheads (the paper), 500-line encoders (an assumption
     the simulator shares: the neck's encoder is not in the paper), the iPOS's 1 ms slow loop.
     Trajectories: A (1 - cos(2 pi f t)) deg (a sine with phase -pi/2 and offset A), at rest at 0
     at t = 0. The drives enable themselves once verified (auto_enable), holding the actual
     position, and then take the trajectory where it is by then (1.8 deg from 0 for drive 1 at
     0.67 s, the lockstep bring-up time).
     canopen_demo/enable and canopen_demo/fault_reset have no writer here: rising edges from a
     test's <drive> or from outside over DDS re-enable the drives and reset faults. Nor has
     canopen_demo/quick_stop, which three_drives_interlocked.xml gives to an interlock: true
     quick-stops all three. -->
<graph name="canopen_three_drives_control">
  <!-- One master per bus; the drives name the same bus and find it in the process. -->
  <component name="master" type="canopen/Master" rate="100">
    <param name="bus" value="virtual:canopen_demo"/>
    <output port="sync" topic="canopen_demo/sync"/>
    <output port="health" topic="canopen_demo/bus_health"/>
  </component>
  <!-- 20 (1 - cos(2 pi 0.1 t)) deg at the output shaft, at most 12.6 deg/s. -->
  <component name="trajectory1" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="20"/>
    <param name="amplitude" value="20"/>
    <param name="frequency" value="0.1"/>
    <param name="phase" value="-1.5707963267948966"/>
    <output port="y" topic="drive1/target_deg"/>
  </component>
  <!-- CSP with the neck's units; heartbeat, SDO and safety timing at their defaults. -->
  <component name="drive1" type="canopen/Cia402Drive">
    <param name="bus" value="virtual:canopen_demo"/>
    <param name="node_id" value="1"/>
    <param name="mode" value="csp"/>
    <param name="encoder_lines" value="500"/>
    <param name="gear_ratio" value="3.7"/>
    <param name="slow_loop_ms" value="1"/>
    <param name="auto_enable" value="true"/>
    <input port="sync" topic="canopen_demo/sync"/>
    <input port="target" topic="drive1/target_deg"/>
    <input port="enable" topic="canopen_demo/enable"/>
    <input port="fault_reset" topic="canopen_demo/fault_reset"/>
    <input port="quick_stop" topic="canopen_demo/quick_stop"/>
    <output port="position" topic="drive1/position_deg"/>
    <output port="velocity" topic="drive1/velocity_deg_s"/>
    <output port="status" topic="drive1/status"/>
    <output port="faults" topic="drive1/faults"/>
  </component>
  <!-- 15 (1 - cos(2 pi 0.15 t)) deg at the output shaft, at most 14.1 deg/s. -->
  <component name="trajectory2" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="15"/>
    <param name="amplitude" value="15"/>
    <param name="frequency" value="0.15"/>
    <param name="phase" value="-1.5707963267948966"/>
    <output port="y" topic="drive2/target_deg"/>
  </component>
  <component name="drive2" type="canopen/Cia402Drive">
    <param name="bus" value="virtual:canopen_demo"/>
    <param name="node_id" value="2"/>
    <param name="mode" value="csp"/>
    <param name="encoder_lines" value="500"/>
    <param name="gear_ratio" value="3.7"/>
    <param name="slow_loop_ms" value="1"/>
    <param name="auto_enable" value="true"/>
    <input port="sync" topic="canopen_demo/sync"/>
    <input port="target" topic="drive2/target_deg"/>
    <input port="enable" topic="canopen_demo/enable"/>
    <input port="fault_reset" topic="canopen_demo/fault_reset"/>
    <input port="quick_stop" topic="canopen_demo/quick_stop"/>
    <output port="position" topic="drive2/position_deg"/>
    <output port="velocity" topic="drive2/velocity_deg_s"/>
    <output port="status" topic="drive2/status"/>
    <output port="faults" topic="drive2/faults"/>
  </component>
  <!-- 10 (1 - cos(2 pi 0.2 t)) deg at the output shaft, at most 12.6 deg/s. -->
  <component name="trajectory3" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="10"/>
    <param name="amplitude" value="10"/>
    <param name="frequency" value="0.2"/>
    <param name="phase" value="-1.5707963267948966"/>
    <output port="y" topic="drive3/target_deg"/>
  </component>
  <component name="drive3" type="canopen/Cia402Drive">
    <param name="bus" value="virtual:canopen_demo"/>
    <param name="node_id" value="3"/>
    <param name="mode" value="csp"/>
    <param name="encoder_lines" value="500"/>
    <param name="gear_ratio" value="3.7"/>
    <param name="slow_loop_ms" value="1"/>
    <param name="auto_enable" value="true"/>
    <input port="sync" topic="canopen_demo/sync"/>
    <input port="target" topic="drive3/target_deg"/>
    <input port="enable" topic="canopen_demo/enable"/>
    <input port="fault_reset" topic="canopen_demo/fault_reset"/>
    <input port="quick_stop" topic="canopen_demo/quick_stop"/>
    <output port="position" topic="drive3/position_deg"/>
    <output port="velocity" topic="drive3/velocity_deg_s"/>
    <output port="status" topic="drive3/status"/>
    <output port="faults" topic="drive3/faults"/>
  </component>
</graph>
