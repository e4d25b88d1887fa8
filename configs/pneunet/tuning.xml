<!-- Tuning the PneuNet's PID by coordinate descent (Algorithm 1 of the PneuNet study) on the
     simulated actuator: std/CoordinateDescentTuner steps the reference through 15, 45, 75 and 90
     deg (5 s each, after 3 s at rest) with each candidate's gains on the PID's gains input,
     measures metric (5), and ends the run with the best gains when the search stops by its rule.
     Against the rig, swap the actuator for pneunet/RigDriver (rig.xml) and run on the wall clock.
     Run: plexus run configs/pneunet/tuning.xml --sim --output-dir out/tuning
     The trace (Fig. 6's data) is out/tuning/coordinate_descent_trace.csv. -->
<graph name="pneunet_tuning" seed="1">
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
</graph>
