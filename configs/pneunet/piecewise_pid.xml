<!-- PneuNet stack, piecewise PID (eq. (4): K(theta_r) constant over each subrange), on the simulated actuator;
     as pid.xml otherwise. Gains: the study's manual gains per subrange (Table II).
     Run: plexus run configs/pneunet/piecewise_pid.xml --sim --duration 60 --output-dir out/pneunet -->
<graph name="pneunet_piecewise_pid" seed="1">
  <topic name="angle" depth="4"/>

  <component name="reference" type="std/SignalSource" rate="100">
    <!-- The study gives no amplitude or offset: 45 +- 30 deg spans its three subranges' midpoints. -->
    <param name="waveform" value="sine"/>
    <param name="offset" value="45"/>
    <param name="amplitude" value="30"/>
    <param name="frequency" value="0.05"/>
    <output port="y" topic="reference"/>
  </component>

  <component name="controller" type="std/Pid" rate="100">
    <param name="schedule" value="piecewise"/>
    <param name="schedule_bounds" value="0, 30, 60, 90"/>
    <param name="kp_schedule" value="1, 1, 1"/>
    <param name="ki_schedule" value="1, 2, 5"/>
    <param name="kd_schedule" value="0, 0, 0"/>
    <param name="output_min" value="0"/>
    <param name="output_max" value="100"/>
    <param name="derivative_on" value="error"/>
    <input port="reference" topic="reference"/>
    <input port="measurement" topic="angle"/>
    <output port="command" topic="duty"/>
  </component>

  <component name="actuator" type="pneunet/Actuator" rate="100">
    <input port="duty" topic="duty"/>
    <output port="resistance" topic="flex_resistance"/>
    <output port="angle" topic="true_angle"/>
    <output port="pressure" topic="pressure"/>
  </component>

  <component name="flex" type="pneunet/FlexCalibration">
    <param name="table_file" value="flex_table.csv"/>
    <input port="resistance" topic="flex_resistance"/>
    <output port="angle" topic="angle"/>
  </component>

  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="reference"/>
    <input port="in" topic="angle"/>
    <input port="in" topic="duty"/>
  </component>
</graph>
