<!-- closed_loop.xml, the estimator in the loop, several DOF moving at once while the rest are held:
     the lower ring phalanx's 20 deg step at 2 s (0.6 -> 0.949 rad), the thumb's swivel stepping
     by 0.15 rad at 2 s, the lower index and the upper middle phalanx on 15 deg (0.26 rad) sines
     about 0.7 rad at 0.2 Hz (the paper's Fig. 5's sine, on two fingers).
     The step: tracking_step.test.xml's bounds on the TRUE angle, the bellows' own overshoot
     exp(-pi z / sqrt(1 - z^2)) = 16.3 % at z = 0.5 (measured 9.5 %), settled into the paper's
     3 deg (0.0524 rad) within 0.5 s (measured 0.075 s) and staying there, its estimate's error
     added (held: at most 0.022 rad in closed_loop_hold.test.xml; measured 0.022 from 2.5 s).
     The swivel's step, a third of the ring's and on a lighter segment, within 3 deg after 0.5 s
     (measured 0.082 s to settle, 0.0135 rad after).
     The sines: the controller's lag tau of 0.06-0.08 s (tracking_sine.test.xml) leaves
     A w tau = 0.26 * 1.257 * 0.08 = 0.026 rad between the estimate and the reference; the
     estimate is off the truth by at most 0.036 rad on a moving phalanx (estimation.test.xml,
     measured), so the true angle stays within 0.026 + 0.036 = 0.062 rad by the sum; the paper's
     3 deg is asserted (measured 0.034 on the index, 0.045 on the upper middle phalanx, the
     estimate's own error 0.024 and 0.041). The DOF held meanwhile, within 3 deg as in
     closed_loop_hold.test.xml (measured 0.014 and 0.015 rad on the upper ring and index
     phalanges, whose parents move). tests/CMakeLists.txt runs it with the sines at 0.5 Hz
     (A w tau = 0.065 rad alone) and it must fail. -->
<test name="hand_closed_loop_step_sine" graph="closed_loop.xml" duration="12">
  <set param="thumb_swivel_reference.amplitude" value="0.15"/>
  <set param="thumb_swivel_reference.start_time" value="2"/>
  <set param="index_lower_reference.waveform" value="sine"/>
  <set param="index_lower_reference.offset" value="0.7"/>
  <set param="index_lower_reference.amplitude" value="0.26"/>
  <set param="index_lower_reference.frequency" value="0.2"/>
  <set param="middle_upper_reference.waveform" value="sine"/>
  <set param="middle_upper_reference.offset" value="0.7"/>
  <set param="middle_upper_reference.amplitude" value="0.26"/>
  <set param="middle_upper_reference.frequency" value="0.2"/>
  <!-- the step of the lower ring phalanx -->
  <expect_overshoot topic="hand/true_joint_angles" field="rad[8]" final="0.949066"
                    max_percent="16.3" from="2"/>
  <expect_settles topic="hand/true_joint_angles" field="rad[8]" target="0.949066" band="0.0524"
                  within="0.5" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="2.5"/>
  <!-- the thumb's swivel -->
  <expect_settles topic="hand/true_joint_angles" field="rad[0]" target="0.45" band="0.0524"
                  within="0.5" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[0]" reference_topic="hand/reference/thumb_swivel"
                reference_field="value" metric="max" max="0.0524" from="2.5"/>
  <!-- the sines -->
  <expect_error topic="hand/true_joint_angles" field="rad[4]" reference_topic="hand/reference/index_lower"
                reference_field="value" metric="max" max="0.0524" from="2"/>
  <expect_error topic="hand/true_joint_angles" field="rad[7]" reference_topic="hand/reference/middle_upper"
                reference_field="value" metric="max" max="0.0524" from="2"/>
  <!-- held, their parents moving -->
  <expect_error topic="hand/true_joint_angles" field="rad[5]" reference_topic="hand/reference/index_upper"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <expect_error topic="hand/true_joint_angles" field="rad[9]" reference_topic="hand/reference/ring_upper"
                reference_field="value" metric="max" max="0.0524" from="1"/>
  <expect_value topic="hand/safe" field="value" at="11.9" equals="0" tolerance="0"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
