<!-- The soft neck's motor level (the soft-neck paper, section 4, Fig. 3), included by every neck
     graph: a canopen/Master on the neck's bus (SYNC at 100 Hz), neck/InverseKinematics from the
     inclination and orientation commands (neck/inclination_command, neck/orientation_command,
     deg) to the three motor angles, and per motor the paper's fractional-order PI of eq. 5
     (C(s) = 1.7595866 + 4.7817906 s^-0.8; crossover 12.06 rad/s, phase margin 60.05 deg on eq. 4:
     plugins/std/fractional_pi/README.md; the text's gains meet the specs too, eq. 5 is the
     controller the paper writes down) on the encoder's position error, its velocity command in
     rpm scaled to the drive's deg/s (k_enc = 6 of eq. 4), sent in cyclic synchronous velocity
     (csv) to canopen/Cia402Drive, nodes 1-3 (the lab's ids), whose own velocity loop is eq. 4's
     lag. Units: Maxon RE 35 with GP32A 3.7:1 and 500-line encoders (an assumption the simulator
     shares; the neck's encoder is not in the paper).
     Safety: each drive's quick_stop input is neck/quick_stop, which the including graph gives to
     an interlock (std/Watchdog: any drive fault, a silent IMU); neck/enable and neck/fault_reset
     have no writer here (a test's <drive> or an operator over DDS). The including graph sets
     master.bus and the drives' bus for other buses. -->
<graph name="neck_motor_loops">
  <component name="master" type="canopen/Master" rate="100">
    <param name="bus" value="virtual:neck"/>
    <output port="sync" topic="neck/sync"/>
    <output port="health" topic="neck/bus_health"/>
  </component>
  <component name="kinematics" type="neck/InverseKinematics" rate="100">
    <input port="inclination" topic="neck/inclination_command"/>
    <input port="orientation" topic="neck/orientation_command"/>
    <output port="motor1" topic="motor1/target_deg"/>
    <output port="motor2" topic="motor2/target_deg"/>
    <output port="motor3" topic="motor3/target_deg"/>
    <output port="in_workspace" topic="neck/in_workspace"/>
  </component>
  <component name="drive1" type="canopen/Cia402Drive">
    <param name="bus" value="virtual:neck"/>
    <param name="node_id" value="1"/>
    <param name="mode" value="csv"/>
    <param name="encoder_lines" value="500"/>
    <param name="gear_ratio" value="3.7"/>
    <param name="slow_loop_ms" value="1"/>
    <param name="auto_enable" value="true"/>
    <input port="sync" topic="neck/sync"/>
    <input port="target" topic="motor1/velocity_command_deg_s"/>
    <input port="enable" topic="neck/enable"/>
    <input port="fault_reset" topic="neck/fault_reset"/>
    <input port="quick_stop" topic="neck/quick_stop"/>
    <output port="position" topic="motor1/position_deg"/>
    <output port="velocity" topic="motor1/velocity_deg_s"/>
    <output port="status" topic="drive1/status"/>
    <output port="faults" topic="drive1/faults"/>
  </component>
  <!-- Eq. 5 on the position error (deg), a velocity command in rpm at the output shaft. -->
  <component name="motor_loop1" type="std/FractionalPi" rate="100">
    <param name="kp" value="1.7595866"/>
    <param name="ki" value="4.7817906"/>
    <param name="lambda" value="0.8"/>
    <param name="output_min" value="-1000"/>
    <param name="output_max" value="1000"/>
    <input port="reference" topic="motor1/target_deg"/>
    <input port="measurement" topic="motor1/position_deg"/>
    <output port="command" topic="motor1/velocity_command_rpm"/>
  </component>
  <!-- k_enc of eq. 4: 360 / 60 deg/s per rpm, the drive's velocity target is in deg/s. -->
  <component name="rpm_to_deg_s1" type="std/Gain">
    <param name="gain" value="6"/>
    <input port="u" topic="motor1/velocity_command_rpm"/>
    <output port="y" topic="motor1/velocity_command_deg_s"/>
  </component>
  <component name="drive2" type="canopen/Cia402Drive">
    <param name="bus" value="virtual:neck"/>
    <param name="node_id" value="2"/>
    <param name="mode" value="csv"/>
    <param name="encoder_lines" value="500"/>
    <param name="gear_ratio" value="3.7"/>
    <param name="slow_loop_ms" value="1"/>
    <param name="auto_enable" value="true"/>
    <input port="sync" topic="neck/sync"/>
    <input port="target" topic="motor2/velocity_command_deg_s"/>
    <input port="enable" topic="neck/enable"/>
    <input port="fault_reset" topic="neck/fault_reset"/>
    <input port="quick_stop" topic="neck/quick_stop"/>
    <output port="position" topic="motor2/position_deg"/>
    <output port="velocity" topic="motor2/velocity_deg_s"/>
    <output port="status" topic="drive2/status"/>
    <output port="faults" topic="drive2/faults"/>
  </component>
  <!-- Eq. 5 on the position error (deg), a velocity command in rpm at the output shaft. -->
  <component name="motor_loop2" type="std/FractionalPi" rate="100">
    <param name="kp" value="1.7595866"/>
    <param name="ki" value="4.7817906"/>
    <param name="lambda" value="0.8"/>
    <param name="output_min" value="-1000"/>
    <param name="output_max" value="1000"/>
    <input port="reference" topic="motor2/target_deg"/>
    <input port="measurement" topic="motor2/position_deg"/>
    <output port="command" topic="motor2/velocity_command_rpm"/>
  </component>
  <!-- k_enc of eq. 4: 360 / 60 deg/s per rpm, the drive's velocity target is in deg/s. -->
  <component name="rpm_to_deg_s2" type="std/Gain">
    <param name="gain" value="6"/>
    <input port="u" topic="motor2/velocity_command_rpm"/>
    <output port="y" topic="motor2/velocity_command_deg_s"/>
  </component>
  <component name="drive3" type="canopen/Cia402Drive">
    <param name="bus" value="virtual:neck"/>
    <param name="node_id" value="3"/>
    <param name="mode" value="csv"/>
    <param name="encoder_lines" value="500"/>
    <param name="gear_ratio" value="3.7"/>
    <param name="slow_loop_ms" value="1"/>
    <param name="auto_enable" value="true"/>
    <input port="sync" topic="neck/sync"/>
    <input port="target" topic="motor3/velocity_command_deg_s"/>
    <input port="enable" topic="neck/enable"/>
    <input port="fault_reset" topic="neck/fault_reset"/>
    <input port="quick_stop" topic="neck/quick_stop"/>
    <output port="position" topic="motor3/position_deg"/>
    <output port="velocity" topic="motor3/velocity_deg_s"/>
    <output port="status" topic="drive3/status"/>
    <output port="faults" topic="drive3/faults"/>
  </component>
  <!-- Eq. 5 on the position error (deg), a velocity command in rpm at the output shaft. -->
  <component name="motor_loop3" type="std/FractionalPi" rate="100">
    <param name="kp" value="1.7595866"/>
    <param name="ki" value="4.7817906"/>
    <param name="lambda" value="0.8"/>
    <param name="output_min" value="-1000"/>
    <param name="output_max" value="1000"/>
    <input port="reference" topic="motor3/target_deg"/>
    <input port="measurement" topic="motor3/position_deg"/>
    <output port="command" topic="motor3/velocity_command_rpm"/>
  </component>
  <!-- k_enc of eq. 4: 360 / 60 deg/s per rpm, the drive's velocity target is in deg/s. -->
  <component name="rpm_to_deg_s3" type="std/Gain">
    <param name="gain" value="6"/>
    <input port="u" topic="motor3/velocity_command_rpm"/>
    <output port="y" topic="motor3/velocity_command_deg_s"/>
  </component>
</graph>
