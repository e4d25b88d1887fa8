<!-- The PneuNet stack of pid.xml split over two machines (docs/deployment.md, "Placing components
     on hosts"): run each part where it belongs, on one domain,
       plexus run configs/pneunet/pid_two_hosts.xml --host robot
       plexus run configs/pneunet/pid_two_hosts.xml --host pc --output-dir out/pneunet
     or the whole stack in one process, in simulated time, hosts ignored:
       plexus run configs/pneunet/pid_two_hosts.xml --sim --duration 60 -->
<graph name="pneunet_pid_two_hosts" seed="1">
  <!-- The actuator's board and its flex sensor on the robot; reference, controller and recording
       on the PC. duty and angle cross between them over DDS; a part that dies is noticed within
       the 200 ms lease, and the other's readers get their safe values. -->
  <host name="robot"/>
  <host name="pc"/>
  <topic name="angle" depth="4" liveliness_ms="200"/>
  <topic name="duty" liveliness_ms="200"/>

  <component name="reference" type="std/SignalSource" host="pc" rate="100">
    <!-- The study gives no amplitude or offset: 45 +- 30 deg spans its three subranges' midpoints. -->
    <param name="waveform" value="sine"/>
    <param name="offset" value="45"/>
    <param name="amplitude" value="30"/>
    <param name="frequency" value="0.05"/>
    <output port="y" topic="reference"/>
  </component>

  <component name="controller" type="std/Pid" host="pc" rate="100">
    <param name="kp" value="1"/>
    <param name="ki" value="2"/>
    <param name="kd" value="0"/>
    <param name="output_min" value="0"/>
    <param name="output_max" value="100"/>
    <param name="derivative_on" value="error"/>
    <input port="reference" topic="reference"/>
    <input port="measurement" topic="angle"/>
    <output port="command" topic="duty"/>
  </component>

  <component name="actuator" type="pneunet/Actuator" host="robot" rate="100">
    <input port="duty" topic="duty"/>
    <output port="resistance" topic="flex_resistance"/>
    <output port="angle" topic="true_angle"/>
    <output port="pressure" topic="pressure"/>
  </component>

  <component name="flex" type="pneunet/FlexCalibration" host="robot">
    <param name="table_file" value="flex_table.csv"/>
    <input port="resistance" topic="flex_resistance"/>
    <output port="angle" topic="angle"/>
  </component>

  <component name="recorder" type="std/CsvRecorder" host="pc" rate="100">
    <input port="in" topic="reference"/>
    <input port="in" topic="angle"/>
    <input port="in" topic="duty"/>
  </component>
</graph>
