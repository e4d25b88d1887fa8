<!-- An EMCY during motion: three_drives_sim.xml with node 3's simulator sending EMCY 0x4310
     (drive over-temperature, emcy_code's default) at 5 s while its trajectory moves at about
     12 deg/s, without leaving Operation enabled. drive3 names node, code and text and commands
     the quick stop with 0x605A = 6 (quick-stop ramp, then hold: a spring-loaded neck must not
     fall); the statusword must show Quick stop active (state 5) within safe_state_deadline_ms
     (50 ms: one cycle for the EMCY to reach the drive, one for the controlword's RPDO to be
     latched at SYNC, one for the TPDO that reports it; measured 40 ms), and the motor stands
     still on the ramp's end (below 0.01 rpm at the output within 0.3 s; measured 0.13 s) until
     the test resets the fault at 6 s (a rising edge of canopen_demo/fault_reset): the drive then
     waits in Switched on (phase 3), still from the reset on (it leaves Quick stop active by
     Switch on disabled, never through Operation enabled), until the rising edge of
     canopen_demo/enable at 6.5 s, and then follows its trajectory again. That edge is enable's
     first sample, so auto_enable is what enabled the drives after their bring-up (a false
     before it would have held them); the other two drives never fault.
     tests/CMakeLists.txt runs it with quick_stop_option = disable_drive (the neck would fall),
     and it must fail. -->
<test name="canopen_emcy_during_motion" graph="three_drives_sim.xml" duration="8">
  <remove component="recorder"/>
  <set param="sim3.emcy_at" value="5"/>
  <drive topic="canopen_demo/enable" field="value" rate="100">
    <value at="6.5" value="1"/>
  </drive>
  <drive topic="canopen_demo/fault_reset" field="value" rate="100">
    <value at="0" value="0"/>
    <value at="6" value="1"/>
  </drive>

  <!-- The reaction: the EMCY named, Quick stop active within the deadline, standing still. -->
  <expect_value topic="drive3/status" field="state" at="4.99" equals="4" tolerance="0"/>
  <expect_value topic="drive3/faults" field="reason" at="5.99" equals="2" tolerance="0"/>
  <expect_value topic="drive3/faults" field="fault_code" at="5.99" equals="17168" tolerance="0"/>
  <expect_settles topic="drive3/status" field="state" target="5" band="0" within="0.05" from="5"
                  to="5.99"/>
  <expect_settles topic="drive3/status" field="phase" target="5" band="0" within="0.05" from="5"
                  to="5.99"/>
  <expect_settles topic="sim3/true_velocity_rpm" field="value" target="0" band="0.01"
                  within="0.3" from="5" to="5.99"/>
  <!-- The fault reset: cleared, Switched on and still until the enable, then tracking again. -->
  <expect_value topic="drive3/status" field="fault_reason" at="6.4" equals="0" tolerance="0"/>
  <expect_value topic="drive3/status" field="phase" at="6.4" equals="3" tolerance="0"/>
  <expect_settles topic="sim3/true_velocity_rpm" field="value" target="0" band="0.01" within="0"
                  from="6" to="6.5"/>
  <expect_settles topic="drive3/status" field="phase" target="4" band="0" within="0.1"
                  from="6.5"/>
  <expect_error topic="sim3/true_position_deg" field="value" reference_topic="drive3/target_deg"
                metric="max" max="0.88" from="7"/>
  <!-- The other drives: untouched. -->
  <expect_settles topic="drive1/status" field="fault_reason" target="0" band="0" within="0"/>
  <expect_settles topic="drive2/status" field="fault_reason" target="0" band="0" within="0"/>
  <expect_error topic="sim1/true_position_deg" field="value" reference_topic="drive1/target_deg"
                metric="max" max="0.88" from="1.5"/>
  <expect_error topic="sim2/true_position_deg" field="value" reference_topic="drive2/target_deg"
                metric="max" max="0.99" from="1.5"/>
</test>
