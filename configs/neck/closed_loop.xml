<!-- The soft neck with its inclination loop closed on the IMU (the paper's section 7, Fig. 15):
     a fractional-order PI of eq. 18 (C(s) = 0.2702503 + 1.4920678 s^-0.9, designed on eq. 17's
     plant 0.65 / (0.156 s + 1) for a 1 rad/s crossover and 100 deg of phase margin: crossover
     1.0002 rad/s, margin 100.0 deg, plugins/std/fractional_pi/README.md) at Ts = 0.025 s turns the
     error between the inclination target and the IMU's inclination into the inclination command
     of the motor level (motor_loops.xml); the orientation stays in open loop, as in the paper.
     On the simulated neck (simulated_neck.xml) with plant.payload grams at the tip.
     The target: 15 deg at orientation 0 from 4 s (after the bring-up and the IMU's calibration).
     Safety: any drive's fault, or the IMU's inclination silent for 0.1 s (after 3 s of grace for
     the calibration), trips the interlock, which quick-stops all three drives (holding).
     Run: plexus run configs/neck/closed_loop.xml --sim --duration 12 --output-dir out/neck
          plexus run configs/neck/closed_loop.xml --sim --duration 12 --set plant.payload=1000
     Tested by closed_loop.test.xml and imu_silent.test.xml. -->
<graph name="neck_closed_loop">
  <include file="motor_loops.xml"/>
  <include file="simulated_neck.xml"/>

  <component name="inclination_target" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="amplitude" value="15"/>
    <param name="start_time" value="4"/>
    <output port="y" topic="neck/inclination_target"/>
  </component>
  <component name="orientation_target" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="neck/orientation_command"/>
  </component>
  <!-- The workspace (neck/InverseKinematics' max_inclination, 40 deg) bounds the command. -->
  <component name="inclination_loop" type="std/FractionalPi" rate="40">
    <param name="kp" value="0.2702503"/>
    <param name="ki" value="1.4920678"/>
    <param name="lambda" value="0.9"/>
    <param name="output_min" value="0"/>
    <param name="output_max" value="40"/>
    <input port="reference" topic="neck/inclination_target"/>
    <input port="measurement" topic="neck/inclination"/>
    <output port="command" topic="neck/inclination_command"/>
  </component>

  <component name="interlock" type="std/Watchdog" rate="100">
    <param name="timeout" value="0.1"/>
    <param name="startup_grace" value="3"/>
    <input port="alive" topic="neck/inclination"/>
    <input port="trip" topic="drive1/faults"/>
    <input port="trip" topic="drive2/faults"/>
    <input port="trip" topic="drive3/faults"/>
    <input port="reset" topic="neck/fault_reset"/>
    <output port="tripped" topic="neck/quick_stop"/>
  </component>

  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="neck/inclination_target"/>
    <input port="in" topic="neck/inclination_command"/>
    <input port="in" topic="neck/inclination"/>
    <input port="in" topic="neck/orientation"/>
    <input port="in" topic="neck/kinematic_inclination"/>
    <input port="in" topic="neck/kinematic_orientation"/>
    <input port="in" topic="plant/true_inclination_deg"/>
  </component>
</graph>
