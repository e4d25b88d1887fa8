<!-- The example closed loop: a square-wave setpoint, a PID controller, a first-order plant, and
     a CSV recorder of setpoint, command and plant output (one file per topic).
     Run: plexus run configs/examples/closed_loop.xml --sim --duration 10 -->
<graph name="closed_loop" seed="1">
  <topic name="setpoint" reliability="reliable" depth="4"/>
  <topic name="command" reliability="reliable" depth="4"/>
  <topic name="plant_output" reliability="reliable" depth="16"/>

  <component name="reference" type="std/SignalSource" rate="100">
    <param name="waveform" value="square"/>
    <param name="amplitude" value="1.0"/>
    <param name="offset" value="0.0"/>
    <param name="frequency" value="0.2"/>
    <output port="y" topic="setpoint"/>
  </component>

  <component name="controller" type="std/Pid" rate="100">
    <param name="kp" value="4.0"/>
    <param name="ki" value="8.0"/>
    <param name="kd" value="0.0"/>
    <param name="output_min" value="-5.0"/>
    <param name="output_max" value="5.0"/>
    <input port="reference" topic="setpoint"/>
    <input port="measurement" topic="plant_output"/>
    <output port="command" topic="command"/>
  </component>

  <component name="plant" type="std/FirstOrderPlant" rate="1000">
    <param name="gain" value="1.0"/>
    <param name="time_constant" value="0.5"/>
    <input port="u" topic="command"/>
    <output port="y" topic="plant_output"/>
  </component>

  <component name="recorder" type="std/CsvRecorder" rate="100">
    <param name="directory" value="."/>
    <input port="in" topic="setpoint"/>
    <input port="in" topic="command"/>
    <input port="in" topic="plant_output"/>
  </component>
</graph>
