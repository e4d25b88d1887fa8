<!-- One drive's fault stops all three: three_drives_interlocked.xml with node 2's simulator
     faulting (EMCY 0x2310, over-current, and Fault) at 4 s, its cause gone after 1 s.
     drive2 reacts to the EMCY that comes first (fault_reason 2); its fault sample trips the
     interlock at its next step, and drives 1 and 3 must be in Quick stop active (state 5) with fault_reason 8
     (quick stop input) within 0.06 s: at most one 10 ms watchdog period after drive2's fault
     sample, which comes at most two SYNC cycles after the fault (the TPDO that shows it), then the
     50 ms safe_state_deadline_ms. All three motors stand still (below 0.01 rpm) within 0.3 s,
     holding (quick_stop_ramp_and_hold) until the reset at 6 s; Switched on (phase 3) from the
     reset on, still, until the enable at 6.5 s, then all track again.
     Measured: Quick stop active 0.05 s after the fault, standing still after 0.21 s.
     tests/CMakeLists.txt runs it with drive 1's quick_stop_option = disable_drive (it would let
     its cable go slack), and it must fail; without the interlock (<remove component=
     "interlock"/>) drives 1 and 3 never stop, and it fails too. -->
<test name="canopen_interlock" graph="three_drives_interlocked.xml" duration="8">
  <remove component="recorder"/>
  <set param="sim2.fault_at" value="4"/>
  <set param="sim2.fault_cause_for" value="1"/>
  <drive topic="canopen_demo/enable" field="value" rate="100">
    <value at="6.5" value="1"/>
  </drive>
  <drive topic="canopen_demo/fault_reset" field="value" rate="100">
    <value at="0" value="0"/>
    <value at="6" value="1"/>
  </drive>

  <expect_value topic="drive2/faults" field="reason" at="5.99" equals="2" tolerance="0"/>
  <expect_value topic="canopen_demo/quick_stop" field="value" at="3.99" equals="0" tolerance="0"/>
  <expect_value topic="canopen_demo/quick_stop" field="value" at="5.99" equals="1" tolerance="0"/>
  <expect_value topic="drive1/status" field="fault_reason" at="5.99" equals="8" tolerance="0"/>
  <expect_value topic="drive3/status" field="fault_reason" at="5.99" equals="8" tolerance="0"/>
  <expect_settles topic="drive1/status" field="state" target="5" band="0" within="0.06" from="4"
                  to="5.99"/>
  <expect_settles topic="drive3/status" field="state" target="5" band="0" within="0.06" from="4"
                  to="5.99"/>
  <expect_settles topic="sim1/true_velocity_rpm" field="value" target="0" band="0.01"
                  within="0.3" from="4" to="5.99"/>
  <expect_settles topic="sim2/true_velocity_rpm" field="value" target="0" band="0.01"
                  within="0.3" from="4" to="5.99"/>
  <expect_settles topic="sim3/true_velocity_rpm" field="value" target="0" band="0.01"
                  within="0.3" from="4" to="5.99"/>
  <!-- The reset clears the interlock and all three drives at once. -->
  <expect_value topic="canopen_demo/quick_stop" field="value" at="6.4" equals="0" tolerance="0"/>
  <expect_value topic="drive1/status" field="phase" at="6.4" equals="3" tolerance="0"/>
  <expect_value topic="drive2/status" field="phase" at="6.4" equals="3" tolerance="0"/>
  <expect_value topic="drive3/status" field="phase" at="6.4" equals="3" tolerance="0"/>
  <expect_settles topic="drive1/status" field="phase" target="4" band="0" within="0.1"
                  from="6.5"/>
  <expect_settles topic="drive2/status" field="phase" target="4" band="0" within="0.1"
                  from="6.5"/>
  <expect_settles topic="drive3/status" field="phase" target="4" band="0" within="0.1"
                  from="6.5"/>
</test>
