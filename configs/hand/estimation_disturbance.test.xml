<!-- estimation.xml with a magnetic disturbance near the upper index phalanx: 30 uT east added to
     its field from 5 s to 10 s (hand/SimulatedHand's disturbance_*). The earth's field there is
     48 uT at 64 deg dip, (0, 21.0, -43.1) uT East-North-Up; with the disturbance its norm is
     |(30, 21.0, -43.1)| = 56.6 uT, 18 % above the reference, beyond criterion (2)'s 10 %: the
     upper index filter refuses every field of the window, 5 s x 100 Hz = 500 (the simulated
     magnetometer gives a new value at every sample), by the norm (the dip check comes after it
     and refuses none of them: its count stays at the 21 fields it refused before the window,
     while the phalanx's 0.6 Hz sine accelerated it), and uses the field again afterwards. No other sensor sees it: the lower
     index phalanx's filter refuses none. With the field refused the heading runs on the
     gyroscope, so the phalanx's orientation error and its joint angle stay within 3 deg
     (measured 0.95 deg and 0.67 deg at most over [5, 15] s). Without criterion (2)
     (--set index_mekf.max_field_norm_deviation=inf --set index_mekf.max_field_dip_deviation_rad=inf)
     the disturbed field tilts and turns the phalanx's estimate by up to 50 deg and its joint
     angle by 6.4 deg, and the last two assertions fail. -->
<test name="hand_estimation_disturbance" graph="estimation.xml" duration="15">
  <set param="hand.disturbance_sensor" value="index_upper"/>
  <set param="hand.disturbance_field" value="[30, 0, 0]"/>
  <set param="hand.disturbance_start" value="5"/>
  <set param="hand.disturbance_duration" value="5"/>
  <expect_value topic="hand/diagnostics/index_upper" field="magnetic_norm.rejections" at="4.99"
                equals="0" tolerance="0"/>
  <expect_value topic="hand/diagnostics/index_upper" field="magnetic_norm.rejected" at="7"
                equals="1" tolerance="0"/>
  <expect_value topic="hand/diagnostics/index_upper" field="magnetic_norm.rejections" at="14.9"
                equals="500" tolerance="1"/>
  <expect_value topic="hand/diagnostics/index_upper" field="magnetic_dip.rejections" at="4.99"
                equals="21" tolerance="0"/>
  <expect_value topic="hand/diagnostics/index_upper" field="magnetic_dip.rejections" at="14.9"
                equals="21" tolerance="0"/>
  <expect_value topic="hand/diagnostics/index_upper" field="magnetometer_used" at="12"
                equals="1" tolerance="0"/>
  <expect_value topic="hand/diagnostics/index_lower" field="magnetic_norm.rejections" at="14.9"
                equals="0" tolerance="0"/>
  <expect_error topic="hand/error/index_upper" field="value" reference_topic="hand/zero"
                metric="max" max="0.052" from="5" to="15"/>
  <expect_error topic="hand/joint_angles" field="rad[5]" reference_topic="hand/true_joint_angles"
                metric="max" max="0.052" from="5" to="15"/>
</test>
