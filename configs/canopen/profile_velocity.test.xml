<!-- Profile velocity end to end: three_drives_sim.xml with drive 1 alone (the others and the
     trajectories removed), in mode profile_velocity with ramps of 40 deg/s^2 up and 80 deg/s^2
     down (0x6083, 0x6084, written at bring-up): 20 deg/s (3.333 rpm at the output) at 1 s, then
     0 at 3 s. target_reached (status) is statusword bit 10, once the drive has the target.
     The stale-command check is off: the target is written twice, not every SYNC.
     Bounds. The ramps take 20/40 = 0.5 s and 20/80 = 0.25 s, starting a latency d after the
     target is written (the RPDO is latched at the next SYNC; measured 9 ms, bounded by 20 ms).
     Eq. 4's velocity loop (a = 54.89 /s) follows a ramp of slope s with a lag of 1/a = 18.2 ms,
     leaving s/a at the ramp's end (0.121 rpm up, 0.243 rpm down), decaying as e^(-a t): into
     0.01 rpm after ln(12.1)/a = 45 ms, ln(24.3)/a = 58 ms.
       at speed within 0.5 + 0.02 + 0.045 = 0.565 s (measured 0.554 s), bound 0.58 s;
       stopped within 0.25 + 0.02 + 0.058 = 0.328 s (measured 0.318 s), bound 0.34 s;
       0.25 s into the ramp up: 6.667 rpm/s (0.25 - d - 0.0182) = 1.412..1.545 rpm (1.485);
       0.125 s into the ramp down: 3.333 - 13.33 (0.125 - d - 0.0182) = 1.909..2.176 rpm (2.033);
       target reached once the ramp ends plus up to two SYNC cycles: 0.54 s and 0.29 s
       (measured 0.52 and 0.27 s).
     tests/CMakeLists.txt runs it with mistakes that must fail: half the acceleration, a 2 ms
     slow loop configured for the 1 ms drive (every speed half what was meant). -->
<test name="canopen_profile_velocity" graph="three_drives_sim.xml" duration="5">
  <remove component="recorder"/>
  <remove component="trajectory1"/>
  <remove component="trajectory2"/>
  <remove component="trajectory3"/>
  <remove component="drive2"/>
  <remove component="drive3"/>
  <remove component="sim2"/>
  <remove component="sim3"/>
  <set param="drive1.mode" value="profile_velocity"/>
  <set param="drive1.command_timeout_ms" value="0"/>
  <set param="drive1.profile_acceleration" value="40"/>
  <set param="drive1.profile_deceleration" value="80"/>
  <drive topic="drive1/target_deg" field="value" rate="100">
    <value at="1" value="20"/>
    <value at="3" value="0"/>
  </drive>

  <expect_value topic="drive1/status" field="phase" at="0.99" equals="4" tolerance="0"/>
  <!-- Up to 20 deg/s. -->
  <expect_value topic="sim1/true_velocity_rpm" field="value" at="1.25" equals="1.4785"
                tolerance="0.067"/>
  <expect_settles topic="sim1/true_velocity_rpm" field="value" target="3.3333333" band="0.01"
                  within="0.58" from="1" to="3"/>
  <expect_settles topic="drive1/velocity_deg_s" field="value" target="20" band="0.06"
                  within="0.6" from="1" to="3"/>
  <expect_value topic="drive1/status" field="target_reached" at="1.25" equals="0" tolerance="0"/>
  <expect_settles topic="drive1/status" field="target_reached" target="1" band="0" within="0.54"
                  from="1" to="2.99"/>
  <!-- Down to 0. -->
  <expect_value topic="sim1/true_velocity_rpm" field="value" at="3.125" equals="2.0425"
                tolerance="0.134"/>
  <expect_settles topic="sim1/true_velocity_rpm" field="value" target="0" band="0.01"
                  within="0.34" from="3"/>
  <expect_value topic="drive1/status" field="target_reached" at="3.1" equals="0" tolerance="0"/>
  <expect_settles topic="drive1/status" field="target_reached" target="1" band="0" within="0.29"
                  from="3"/>
  <expect_settles topic="drive1/status" field="fault_reason" target="0" band="0" within="0"/>
  <expect_state component="drive1" state="fault" expect="never"/>
</test>
