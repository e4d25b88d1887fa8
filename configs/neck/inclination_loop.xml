<!-- The soft neck's IMU loop (the paper's section 7, Fig. 15), included by closed_loop.xml,
     closed_loop_udp.xml and hardware.xml: a fractional-order PI of eq. 18 (C(s) = 0.2702503 +
     1.4920678 s^-0.9, designed on eq. 17's plant 0.65 / (0.156 s + 1) for a 1 rad/s crossover and
     100 deg of phase margin: crossover 1.0002 rad/s, margin 100.0 deg,
     plugins/std/fractional_pi/README.md) at Ts = 0.025 s turns the error between the inclination
     target and the IMU's inclination (neck/inclination) into the inclination command of the
     motor level (motor_loops.xml); the orientation stays in open loop, as in the paper.
     The target: 15 deg at orientation 0 from 4 s (after the bring-up and the IMU's calibration).
     Safety: any drive's fault, or the IMU's inclination silent for 0.1 s (after 3 s of grace for
     the calibration), trips the interlock (std/Watchdog), which latches neck/quick_stop, every
     drive's quick_stop input: all three quick-stop (holding). neck/fault_reset clears it. -->
<graph name="neck_inclination_loop">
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
</graph>
