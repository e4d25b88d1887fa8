<!-- tracking.xml: small, precise steps of the lower ring phalanx (the paper's Fig. 5(a, b)):
     from 0.6 rad up by 2 and 3 deg, down by 4 and 5 deg, every 1.5 s. The paper's goal, an error
     below 3 deg (0.0524 rad), from 0.3 s after each step to the next (the step's own size is the
     error at the step); at most 0.5 deg (0.0087 rad) from 1 s after each step: the integral has
     then taken out what the fitted curve leaves (hysteresis of up to 2 f_h / k(p) = 0.012 rad
     between the sweeps' mean and either branch, gravity). tests/CMakeLists.txt runs it without
     the integral (ki 0, what remains is the hysteresis) and it must fail. -->
<test name="hand_tracking_small_steps" graph="tracking.xml" duration="7.5">
  <remove component="ring_lower_reference"/>
  <drive topic="hand/reference/ring_lower" field="value" rate="100">
    <value at="0" value="0.6"/>
    <value at="1.5" value="0.634907"/>
    <value at="3" value="0.687267"/>
    <value at="4.5" value="0.617454"/>
    <value at="6" value="0.530188"/>
  </drive>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="1.8" to="2.99"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="3.3" to="4.49"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="4.8" to="5.99"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="6.3" to="7.5"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0087" from="2.5" to="2.99"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0087" from="4" to="4.49"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0087" from="5.5" to="5.99"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0087" from="7" to="7.5"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
