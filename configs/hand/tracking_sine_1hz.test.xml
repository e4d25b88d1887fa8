<!-- tracking.xml: the sine of tracking_sine.test.xml at 1 Hz, 5 deg (0.0873 rad) about 0.7 rad:
     with the effective delay tau of 0.06-0.08 s (tracking_sine.test.xml), the error peaks near
     A w tau = 0.0873 * 6.283 * 0.08 = 0.044 rad, under the paper's 3 deg (0.0524): asserted
     (measured 0.045 rad). At 15 deg the same lag gives 0.12 rad: this plant follows a 1 Hz sine
     within 3 deg only up to about 6 deg of amplitude. tests/CMakeLists.txt runs it
     at 15 deg and it must fail. -->
<test name="hand_tracking_sine_1hz" graph="tracking.xml" duration="8">
  <set param="ring_lower_reference.waveform" value="sine"/>
  <set param="ring_lower_reference.offset" value="0.7"/>
  <set param="ring_lower_reference.amplitude" value="0.0873"/>
  <set param="ring_lower_reference.frequency" value="1"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="2"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
