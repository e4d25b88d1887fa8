<!-- The soft neck in open loop (the paper's section 6): the motor loops hold the angles the
     inverse kinematics computes for the inclination and orientation targets, and nothing looks
     at the tip. On the simulated neck (simulated_neck.xml) with plant.payload grams at the tip.
     The target: 15 deg of inclination at orientation 0 from 4 s (after the drives' bring-up,
     0.67 s, and the IMU's calibration, 2.5 s). The IMU's inclination (neck/inclination) shows how
     far from the target the spring really bends: short at low payloads, past it at high ones.
     Run: plexus run configs/neck/open_loop.xml --sim --duration 10 --output-dir out/neck
          plexus run configs/neck/open_loop.xml --sim --duration 10 --set plant.payload=0
     Tested by open_loop.test.xml. -->
<graph name="neck_open_loop">
  <include file="motor_loops.xml"/>
  <include file="simulated_neck.xml"/>

  <component name="inclination_target" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="amplitude" value="15"/>
    <param name="start_time" value="4"/>
    <output port="y" topic="neck/inclination_command"/>
  </component>
  <component name="orientation_target" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="offset" value="0"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="neck/orientation_command"/>
  </component>

  <!-- Any drive's fault quick-stops all three (std/Watchdog); neck/fault_reset clears it. -->
  <component name="interlock" type="std/Watchdog" rate="100">
    <input port="trip" topic="drive1/faults"/>
    <input port="trip" topic="drive2/faults"/>
    <input port="trip" topic="drive3/faults"/>
    <input port="reset" topic="neck/fault_reset"/>
    <output port="tripped" topic="neck/quick_stop"/>
  </component>

  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="neck/inclination_command"/>
    <input port="in" topic="neck/inclination"/>
    <input port="in" topic="neck/orientation"/>
    <input port="in" topic="neck/kinematic_inclination"/>
    <input port="in" topic="plant/true_inclination_deg"/>
    <input port="in" topic="motor1/target_deg"/>
    <input port="in" topic="motor1/position_deg"/>
  </component>
</graph>
