<!-- The identification run of the soft-neck paper's Fig. 14 (section 7): the neck in open loop
     (motor loops only, as open_loop.xml) follows an inclination command that ramps from 0 to
     10 deg in 10 s, from 4 s (after the drives' bring-up, 0.67 s, and the IMU's calibration,
     2.5 s), at orientation 0; std/RlsFirstOrder at Ts = 0.025 s (40 Hz, the paper's) fits the
     first-order plant kn / (tau s + 1) from the inclination command (u) to the IMU's measured
     inclination (y, neck/inclination) on line, and writes kn on neck/identified_gain and tau
     (s) on neck/identified_time_constant. On the simulated neck (simulated_neck.xml) with
     plant.payload grams at the tip; the paper ran it for several payloads, and chose the mean
     estimates at 500 g for eq. 17 (kn 0.65, tau 0.156 s).
     Run: plexus run configs/neck/identification.xml --sim --duration 14 --output-dir out/neck
          plexus run configs/neck/identification.xml --sim --duration 14 --set plant.payload=1000
     Tested by identification.test.xml. -->
<graph name="neck_identification">
  <include file="motor_loops.xml"/>
  <include file="simulated_neck.xml"/>

  <component name="inclination_target" type="std/SignalSource" rate="100">
    <param name="waveform" value="ramp"/>
    <param name="amplitude" value="10"/>
    <param name="start_time" value="4"/>
    <param name="ramp_duration" value="10"/>
    <output port="y" topic="neck/inclination_command"/>
  </component>
  <component name="orientation_target" type="std/SignalSource" rate="100">
    <param name="waveform" value="step"/>
    <param name="amplitude" value="0"/>
    <output port="y" topic="neck/orientation_command"/>
  </component>

  <component name="identification" type="std/RlsFirstOrder" rate="40">
    <input port="u" topic="neck/inclination_command"/>
    <input port="y" topic="neck/inclination"/>
    <output port="gain" topic="neck/identified_gain"/>
    <output port="time_constant" topic="neck/identified_time_constant"/>
  </component>

  <!-- Any drive's fault quick-stops all three (std/Watchdog); neck/fault_reset clears it. -->
  <component name="interlock" type="std/Watchdog" rate="100">
    <input port="trip" topic="drive1/faults"/>
    <input port="trip" topic="drive2/faults"/>
    <input port="trip" topic="drive3/faults"/>
    <input port="reset" topic="neck/fault_reset"/>
    <output port="tripped" topic="neck/quick_stop"/>
  </component>

  <component name="recorder" type="std/CsvRecorder" rate="40">
    <input port="in" topic="neck/inclination_command"/>
    <input port="in" topic="neck/inclination"/>
    <input port="in" topic="neck/identified_gain"/>
    <input port="in" topic="neck/identified_time_constant"/>
  </component>
</graph>
