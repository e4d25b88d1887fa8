<!-- Tuning the PneuNet's PID on the real rig: tuning.xml with pneunet/Actuator swapped for
     pneunet/RigDriver, as rig.xml does for pid.xml. Wall clock only (the driver refuses lockstep
     time), so each experiment takes its real 23 s (3 s rest, then 15, 45, 75, 90 deg for 5 s
     each), as the study's 96 iterations did on its rig; the run ends by itself when the search
     stops. Without the rig, pneunet_board_sim plays the board:
       build/bin/pneunet_board_sim --link /tmp/pneunet_rig &
       plexus run configs/pneunet/rig_tuning.xml --set rig.device=/tmp/pneunet_rig \
         --output-dir out/rig_tuning
     For a subrange, one reference: --set tuner.references=45 -->
<graph name="pneunet_rig_tuning" seed="1">
  <topic name="angle" depth="4"/>

  <component name="tuner" type="std/CoordinateDescentTuner" rate="100">
    <param name="references" value="15, 45, 75, 90"/>
    <param name="hold_time" value="5"/>
    <param name="rest_reference" value="0"/>
    <param name="rest_time" value="3"/>
    <param name="random_low" value="0, 0, 0"/>
    <param name="random_high" value="2, 5, 0.1"/>
    <param name="random_max_step" value="0.5, 1, 0.05"/>
    <param name="stop_threshold" value="0.01"/>
    <param name="max_iterations" value="100"/>
    <input port="measurement" topic="angle"/>
    <output port="reference" topic="reference"/>
    <output port="gains" topic="gains"/>
    <output port="metric" topic="metric"/>
    <output port="best_metric" topic="best_metric"/>
  </component>

  <component name="controller" type="std/Pid" rate="100">
    <param name="output_min" value="0"/>
    <param name="output_max" value="100"/>
    <param name="derivative_on" value="error"/>
    <input port="reference" topic="reference"/>
    <input port="measurement" topic="angle"/>
    <input port="gains" topic="gains"/>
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
</graph>
