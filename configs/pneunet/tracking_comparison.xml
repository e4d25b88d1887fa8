<!-- Six PneuNet stacks side by side, for tracking_comparison.test.xml: each controller variant of
     pid.xml, piecewise_pid.xml and fuzzy_pid.xml (the study's manual gains, Table II) on a
     simulated actuator of its own, once on a 0.05 Hz and once on a 2 Hz reference (45 +- 30 deg).
     Stacks share nothing; every topic is suffixed with <variant>_<slow|fast>. -->
<graph name="pneunet_tracking_comparison" seed="1">

  <component name="reference_pid_slow" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="45"/>
    <param name="amplitude" value="30"/>
    <param name="frequency" value="0.05"/>
    <output port="y" topic="reference_pid_slow"/>
  </component>
  <component name="controller_pid_slow" type="std/Pid" rate="100">
    <param name="kp" value="1"/>
    <param name="ki" value="2"/>
    <param name="output_min" value="0"/>
    <param name="output_max" value="100"/>
    <param name="derivative_on" value="error"/>
    <input port="reference" topic="reference_pid_slow"/>
    <input port="measurement" topic="angle_pid_slow"/>
    <output port="command" topic="duty_pid_slow"/>
  </component>
  <component name="actuator_pid_slow" type="pneunet/Actuator" rate="100">
    <input port="duty" topic="duty_pid_slow"/>
    <output port="resistance" topic="flex_resistance_pid_slow"/>
    <output port="angle" topic="true_angle_pid_slow"/>
    <output port="pressure" topic="pressure_pid_slow"/>
  </component>
  <component name="flex_pid_slow" type="pneunet/FlexCalibration">
    <param name="table_file" value="flex_table.csv"/>
    <input port="resistance" topic="flex_resistance_pid_slow"/>
    <output port="angle" topic="angle_pid_slow"/>
  </component>

  <component name="reference_pid_fast" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="45"/>
    <param name="amplitude" value="30"/>
    <param name="frequency" value="2"/>
    <output port="y" topic="reference_pid_fast"/>
  </component>
  <component name="controller_pid_fast" type="std/Pid" rate="100">
    <param name="kp" value="1"/>
    <param name="ki" value="2"/>
    <param name="output_min" value="0"/>
    <param name="output_max" value="100"/>
    <param name="derivative_on" value="error"/>
    <input port="reference" topic="reference_pid_fast"/>
    <input port="measurement" topic="angle_pid_fast"/>
    <output port="command" topic="duty_pid_fast"/>
  </component>
  <component name="actuator_pid_fast" type="pneunet/Actuator" rate="100">
    <input port="duty" topic="duty_pid_fast"/>
    <output port="resistance" topic="flex_resistance_pid_fast"/>
    <output port="angle" topic="true_angle_pid_fast"/>
    <output port="pressure" topic="pressure_pid_fast"/>
  </component>
  <component name="flex_pid_fast" type="pneunet/FlexCalibration">
    <param name="table_file" value="flex_table.csv"/>
    <input port="resistance" topic="flex_resistance_pid_fast"/>
    <output port="angle" topic="angle_pid_fast"/>
  </component>

  <component name="reference_piecewise_slow" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="45"/>
    <param name="amplitude" value="30"/>
    <param name="frequency" value="0.05"/>
    <output port="y" topic="reference_piecewise_slow"/>
  </component>
  <component name="controller_piecewise_slow" type="std/Pid" rate="100">
    <param name="schedule" value="piecewise"/>
    <param name="schedule_bounds" value="0, 30, 60, 90"/>
    <param name="kp_schedule" value="1, 1, 1"/>
    <param name="ki_schedule" value="1, 2, 5"/>
    <param name="output_min" value="0"/>
    <param name="output_max" value="100"/>
    <param name="derivative_on" value="error"/>
    <input port="reference" topic="reference_piecewise_slow"/>
    <input port="measurement" topic="angle_piecewise_slow"/>
    <output port="command" topic="duty_piecewise_slow"/>
  </component>
  <component name="actuator_piecewise_slow" type="pneunet/Actuator" rate="100">
    <input port="duty" topic="duty_piecewise_slow"/>
    <output port="resistance" topic="flex_resistance_piecewise_slow"/>
    <output port="angle" topic="true_angle_piecewise_slow"/>
    <output port="pressure" topic="pressure_piecewise_slow"/>
  </component>
  <component name="flex_piecewise_slow" type="pneunet/FlexCalibration">
    <param name="table_file" value="flex_table.csv"/>
    <input port="resistance" topic="flex_resistance_piecewise_slow"/>
    <output port="angle" topic="angle_piecewise_slow"/>
  </component>

  <component name="reference_piecewise_fast" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="45"/>
    <param name="amplitude" value="30"/>
    <param name="frequency" value="2"/>
    <output port="y" topic="reference_piecewise_fast"/>
  </component>
  <component name="controller_piecewise_fast" type="std/Pid" rate="100">
    <param name="schedule" value="piecewise"/>
    <param name="schedule_bounds" value="0, 30, 60, 90"/>
    <param name="kp_schedule" value="1, 1, 1"/>
    <param name="ki_schedule" value="1, 2, 5"/>
    <param name="output_min" value="0"/>
    <param name="output_max" value="100"/>
    <param name="derivative_on" value="error"/>
    <input port="reference" topic="reference_piecewise_fast"/>
    <input port="measurement" topic="angle_piecewise_fast"/>
    <output port="command" topic="duty_piecewise_fast"/>
  </component>
  <component name="actuator_piecewise_fast" type="pneunet/Actuator" rate="100">
    <input port="duty" topic="duty_piecewise_fast"/>
    <output port="resistance" topic="flex_resistance_piecewise_fast"/>
    <output port="angle" topic="true_angle_piecewise_fast"/>
    <output port="pressure" topic="pressure_piecewise_fast"/>
  </component>
  <component name="flex_piecewise_fast" type="pneunet/FlexCalibration">
    <param name="table_file" value="flex_table.csv"/>
    <input port="resistance" topic="flex_resistance_piecewise_fast"/>
    <output port="angle" topic="angle_piecewise_fast"/>
  </component>

  <component name="reference_fuzzy_slow" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="45"/>
    <param name="amplitude" value="30"/>
    <param name="frequency" value="0.05"/>
    <output port="y" topic="reference_fuzzy_slow"/>
  </component>
  <component name="controller_fuzzy_slow" type="std/Pid" rate="100">
    <param name="schedule" value="fuzzy"/>
    <param name="schedule_bounds" value="0, 30, 60, 90"/>
    <param name="kp_schedule" value="1, 1, 1"/>
    <param name="ki_schedule" value="1, 2, 5"/>
    <param name="output_min" value="0"/>
    <param name="output_max" value="100"/>
    <param name="derivative_on" value="error"/>
    <input port="reference" topic="reference_fuzzy_slow"/>
    <input port="measurement" topic="angle_fuzzy_slow"/>
    <output port="command" topic="duty_fuzzy_slow"/>
  </component>
  <component name="actuator_fuzzy_slow" type="pneunet/Actuator" rate="100">
    <input port="duty" topic="duty_fuzzy_slow"/>
    <output port="resistance" topic="flex_resistance_fuzzy_slow"/>
    <output port="angle" topic="true_angle_fuzzy_slow"/>
    <output port="pressure" topic="pressure_fuzzy_slow"/>
  </component>
  <component name="flex_fuzzy_slow" type="pneunet/FlexCalibration">
    <param name="table_file" value="flex_table.csv"/>
    <input port="resistance" topic="flex_resistance_fuzzy_slow"/>
    <output port="angle" topic="angle_fuzzy_slow"/>
  </component>

  <component name="reference_fuzzy_fast" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="45"/>
    <param name="amplitude" value="30"/>
    <param name="frequency" value="2"/>
    <output port="y" topic="reference_fuzzy_fast"/>
  </component>
  <component name="controller_fuzzy_fast" type="std/Pid" rate="100">
    <param name="schedule" value="fuzzy"/>
    <param name="schedule_bounds" value="0, 30, 60, 90"/>
    <param name="kp_schedule" value="1, 1, 1"/>
    <param name="ki_schedule" value="1, 2, 5"/>
    <param name="output_min" value="0"/>
    <param name="output_max" value="100"/>
    <param name="derivative_on" value="error"/>
    <input port="reference" topic="reference_fuzzy_fast"/>
    <input port="measurement" topic="angle_fuzzy_fast"/>
    <output port="command" topic="duty_fuzzy_fast"/>
  </component>
  <component name="actuator_fuzzy_fast" type="pneunet/Actuator" rate="100">
    <input port="duty" topic="duty_fuzzy_fast"/>
    <output port="resistance" topic="flex_resistance_fuzzy_fast"/>
    <output port="angle" topic="true_angle_fuzzy_fast"/>
    <output port="pressure" topic="pressure_fuzzy_fast"/>
  </component>
  <component name="flex_fuzzy_fast" type="pneunet/FlexCalibration">
    <param name="table_file" value="flex_table.csv"/>
    <input port="resistance" topic="flex_resistance_fuzzy_fast"/>
    <output port="angle" topic="angle_fuzzy_fast"/>
  </component>
</graph>
