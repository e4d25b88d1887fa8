<!-- tracking.xml: a sine of the lower ring phalanx's reference, 15 deg (0.26 rad) about 0.7 rad at
     0.2 Hz (the paper's Fig. 5's sine). What stays is the plant's lag: the pressure loop's
     tau_p = 0.03 s, the bellows' phase delay 2 z / w_n (z 0.42 and w_n about 35 rad/s at 40 kPa:
     0.024 s) and half a control period (0.005 s), an effective delay tau of about 0.06-0.08 s,
     so the error of a sine A sin(w t) peaks near A w tau = 0.26 * 1.257 * 0.08 = 0.026 rad: bound
     0.03 rad (measured 0.0235), within the paper's 3 deg (0.0524). tracking_sine_1hz.test.xml
     runs 1 Hz. tests/CMakeLists.txt runs it at 0.5 Hz (A w tau = 0.065 rad) and it must fail. -->
<test name="hand_tracking_sine" graph="tracking.xml" duration="12">
  <set param="ring_lower_reference.waveform" value="sine"/>
  <set param="ring_lower_reference.offset" value="0.7"/>
  <set param="ring_lower_reference.amplitude" value="0.26"/>
  <set param="ring_lower_reference.frequency" value="0.2"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.03" from="2"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="rms" max="0.0185" from="2"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
