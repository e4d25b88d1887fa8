<!-- tracking.xml: the lower ring phalanx held at 0.7 rad and blocked (the paper's Fig. 6(a): "we
     manually moved and blocked the finger"): hand/SimulatedHand's external torque, -0.5 N m from
     3 s for 4 s. At p_max = 2e5 Pa the chamber holds a p_max - k(p_max) th = 0.378 - 0.18 * 0.7 =
     0.25 N m at the reference, so the finger is pushed back onto its extension stop and the
     setpoint saturates at p_max. Conditional integration (anti_windup clamping) freezes the
     integral where the output reached p_max, I* <= p_max - p_ff(0.7): after the release the
     finger flies up and the integral unwinds from at most 1.6e5 Pa at ki |e| = 1e5 Pa/(rad s)
     times an error of about 1 rad (the flexion stop 1.75 rad against 0.7), within about 2 s, and
     the phalanx settles into the paper's 3 deg (0.0524 rad) within 3.5 s (measured 3.15 s).
     tracking_blocked_windup.test.xml runs it without the anti-windup. -->
<test name="hand_tracking_blocked" graph="tracking.xml" duration="12">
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
  <expect_settles topic="hand/joint_angles" field="rad[8]" target="0.7" band="0.0524" within="3.5"
                  from="7"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="10.5"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
