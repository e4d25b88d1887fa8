<!-- PneuNet stack on the real rig: pid.xml with pneunet/Actuator swapped for pneunet/RigDriver
     (plugins/pneunet/rig_driver/README.md), the board's serial line in place of the model. The
     driver refuses a lockstep run: run on the wall clock. The serial device and its baud rate are
     the driver's parameters; without the rig, build/bin/pneunet_board_sim plays the board:
       build/bin/pneunet_board_sim --link /tmp/pneunet_rig &
       plexus run configs/pneunet/rig.xml --duration 60 --set rig.device=/tmp/pneunet_rig
     flex_table.csv is the simulated sensor's calibration: on the rig, measure its own. -->
<graph name="pneunet_rig" seed="1">
  <topic name="angle" depth="4"/>

  <component name="reference" type="std/SignalSource" rate="100">
    <!-- As pid.xml: 45 +- 30 deg spans the study's three subranges' midpoints. -->
    <param name="waveform" value="sine"/>
    <param name="offset" value="45"/>
    <param name="amplitude" value="30"/>
    <param name="frequency" value="0.05"/>
    <output port="y" topic="reference"/>
  </component>

  <component name="controller" type="std/Pid" rate="100">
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

  <component name="rig" type="pneunet/RigDriver" rate="100">
    <param name="device" value="/dev/serial/by-id/usb-Arduino__www.arduino.cc__Mega_2560-if00"/>
    <param name="baud" value="115200"/>
    <input port="duty" topic="duty"/>
    <output port="resistance" topic="flex_resistance"/>
    <output port="applied_duty" topic="applied_duty"/>
    <output port="health" topic="rig/health"/>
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
    <input port="in" topic="applied_duty"/>
  </component>
</graph>
