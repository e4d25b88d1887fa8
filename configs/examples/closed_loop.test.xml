<!-- Integration test of the example closed loop (closed_loop.xml): the PID tracks the square-wave
     setpoint (+1 for 2.5 s, then -1) through the first-order plant. Run: plexus test THIS_FILE
     The recorder is removed: a test writes no files into the directory it runs in. -->
<test name="closed_loop" graph="closed_loop.xml" duration="5">
  <remove component="recorder"/>

  <!-- The step up at t = 0 -->
  <expect_settles topic="plant_output" field="value" target="1" band="0.02" within="0.6" to="2.5"/>
  <expect_overshoot topic="plant_output" field="value" final="1" max_percent="1" to="2.5"/>
  <expect_value topic="plant_output" field="value" at="2.4" equals="1" tolerance="0.001"/>
  <!-- The step down at t = 2.5 s -->
  <expect_settles topic="plant_output" field="value" target="-1" band="0.02" within="1.3"
                  from="2.5"/>
  <expect_overshoot topic="plant_output" field="value" final="-1" max_percent="1" from="2.5"/>
  <!-- Tracking: once settled (the window ends before the step down), and over the whole run -->
  <expect_error topic="plant_output" field="value" reference_topic="setpoint" metric="max"
                max="0.01" from="1" to="2.49"/>
  <expect_error topic="plant_output" field="value" reference_topic="setpoint" metric="rms"
                max="0.3"/>
  <!-- Timing and health -->
  <expect_rate topic="command" min_hz="100"/>
  <expect_rate topic="plant_output" min_hz="1000"/>
  <expect_deadline component="controller" port="measurement" max="0.002"/>
  <expect_state component="controller" state="fault" expect="never"/>
  <expect_state component="plant" state="active" from="4.9"/>
</test>
