<!-- closed_loop.xml holding all twelve DOF (references.xml: the swivels at 0.3 rad, every bend
     at 0.6 rad; the lower ring phalanx's step taken out), the estimator in the loop.
     The controller drives the ESTIMATE onto the reference: from 2 s (the start brings each
     finger up from 0 Pa, and the integral takes out the rest of the fitted curve's residue
     within about a second, as in tracking_small_steps.test.xml) within 0.5 deg (0.0087 rad) of
     it, that file's steady-state bound (measured 0.0026 to 0.0047 rad); the thumb's swivel
     within 1 deg (0.0175): its estimate, through the thumb's base, is among the noisiest
     (orientation MAE 0.015 rad, its swivel 0.013 rad on average, in estimation.test.xml) and
     moves faster than the loop follows (measured 0.0145).
     The TRUE angle is then off by the estimate's own error besides: at most 0.036 rad on a
     moving hand in estimation.test.xml, so by the sum within 0.0175 + 0.036 = 0.054 rad;
     asserted is the paper's 3 deg (0.0524 rad), from 1 s (measured 0.0035 to 0.022 rad: a held
     phalanx is estimated better than a moving one).
     The upper thumb phalanx, on feedforward alone: half the hysteresis loop, f_h / k(p) =
     5e-4 / (0.02 + 2e-7 * 1.8e4) = 0.021 rad, plus the change of gravity's torque from the
     sweep's pose (the lower thumb phalanx vented, near 0.17 rad) to this one (0.6 rad): at most
     m g L/2 * 0.43 = 2.8e-3 * 0.43 = 1.2e-3 N m, 0.051 rad over k(p): bound 0.072 rad
     (measured 0.050).
     tests/CMakeLists.txt runs it with hand/JointAngles' zero angles all 0 (the thumb's swivel
     then reads 60 deg off) and it must fail. -->
<test name="hand_closed_loop_hold" graph="closed_loop.xml" duration="6">
  <set param="ring_lower_reference.amplitude" value="0"/>
  <!-- thumb_swivel -->
  <expect_error topic="hand/joint_angles" field="rad[0]" reference_topic="hand/reference/thumb_swivel"
                reference_field="value" metric="max" max="0.0175" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[0]" reference_topic="hand/reference/thumb_swivel"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <!-- thumb_lower -->
  <expect_error topic="hand/joint_angles" field="rad[1]" reference_topic="hand/reference/thumb_lower"
                reference_field="value" metric="max" max="0.0087" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[1]" reference_topic="hand/reference/thumb_lower"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <!-- thumb_upper: feedforward alone -->
  <expect_error topic="hand/true_joint_angles" field="rad[2]" reference_topic="hand/reference/thumb_upper"
                reference_field="value" metric="max" max="0.072" from="1"/>
  <!-- index_swivel -->
  <expect_error topic="hand/joint_angles" field="rad[3]" reference_topic="hand/reference/index_swivel"
                reference_field="value" metric="max" max="0.0087" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[3]" reference_topic="hand/reference/index_swivel"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <!-- index_lower -->
  <expect_error topic="hand/joint_angles" field="rad[4]" reference_topic="hand/reference/index_lower"
                reference_field="value" metric="max" max="0.0087" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[4]" reference_topic="hand/reference/index_lower"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <!-- index_upper -->
  <expect_error topic="hand/joint_angles" field="rad[5]" reference_topic="hand/reference/index_upper"
                reference_field="value" metric="max" max="0.0087" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[5]" reference_topic="hand/reference/index_upper"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <!-- middle_lower -->
  <expect_error topic="hand/joint_angles" field="rad[6]" reference_topic="hand/reference/middle_lower"
                reference_field="value" metric="max" max="0.0087" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[6]" reference_topic="hand/reference/middle_lower"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <!-- middle_upper -->
  <expect_error topic="hand/joint_angles" field="rad[7]" reference_topic="hand/reference/middle_upper"
                reference_field="value" metric="max" max="0.0087" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[7]" reference_topic="hand/reference/middle_upper"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <!-- ring_lower -->
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0087" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <!-- ring_upper -->
  <expect_error topic="hand/joint_angles" field="rad[9]" reference_topic="hand/reference/ring_upper"
                reference_field="value" metric="max" max="0.0087" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[9]" reference_topic="hand/reference/ring_upper"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <!-- little_lower -->
  <expect_error topic="hand/joint_angles" field="rad[10]" reference_topic="hand/reference/little_lower"
                reference_field="value" metric="max" max="0.0087" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[10]" reference_topic="hand/reference/little_lower"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <!-- little_upper -->
  <expect_error topic="hand/joint_angles" field="rad[11]" reference_topic="hand/reference/little_upper"
                reference_field="value" metric="max" max="0.0087" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[11]" reference_topic="hand/reference/little_upper"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <expect_value topic="hand/safe" field="value" at="5.9" equals="0" tolerance="0"/>
  <expect_rate topic="hand/joint_angles" min_hz="100" from="1"/>
  <expect_rate topic="hand/setpoints" min_hz="100" from="1"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
