<!-- tracking_blocked.test.xml without the anti-windup (anti_windup none), the effect shown
     against it: during the 4 s at p_max the integral grows by ki |e| t, about 1e5 * 0.94 * 4 =
     3.8e5 Pa beyond what the limit lets through, and unwinds at ki |e| with |e| of about 1 rad
     (the finger on its flexion stop) for some 4 s after the release: 3.5 s after it the phalanx
     is still more than 0.3 rad off (measured 0.53 rad), where the anti-windup's run is within
     3 deg (measured 0.029 rad), and it has not settled into 3 deg by the end (5 s after). -->
<test name="hand_tracking_blocked_windup" graph="tracking.xml" duration="12">
  <set param="controller.anti_windup" value="none"/>
  <set param="ring_lower_reference.offset" value="0.7"/>
  <set param="ring_lower_reference.amplitude" value="0"/>
  <set param="hand.external_torque_dof" value="ring_lower"/>
  <set param="hand.external_torque" value="-0.5"/>
  <set param="hand.external_torque_start" value="3"/>
  <set param="hand.external_torque_duration" value="4"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="1.5" to="2.99"/>
  <expect_value topic="hand/setpoints" field="gauge_pa[8]" at="6.9" equals="2e5" tolerance="5000"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="mean_abs" min="0.8" from="4" to="6.99"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" min="0.3" from="10.5"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
