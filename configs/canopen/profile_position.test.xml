<!-- Profile position end to end: three_drives_sim.xml with drive 1 alone (the others and the
     trajectories removed), in mode profile_position with a 20 deg/s, 40 deg/s^2 trapezoid
     (0x6081, 0x6083, 0x6084, written at bring-up), moving to 30 deg at 1 s and to -10 deg at 4 s.
     Each target is handed over by the set-point handshake (controlword bit 4 held until
     statusword bit 12, bit 5 change set immediately); target_reached (status) is bit 10.
     The stale-command check is off: a profile move is commanded once, not every SYNC.
     Time bounds. A trapezoid of distance D with top speed v and ramps a = d: ramps of v/a = 0.5 s
     and v^2/(2a) = 5 deg each, a cruise of (D - 10)/v:
       move 1, D = 30 deg: T = 0.5 + 1.0 + 0.5 = 2.0 s;  move 2, D = 40 deg: T = 2.5 s.
     The move starts a latency d after the target is written: the RPDO is latched at the next
     SYNC (10 ms; measured d = 8-9 ms, the drive steps within the SYNC's millisecond), so d is in
     [0, 20 ms]. The simulator's position loop (Kp = 20 /s around eq. 4, with the trapezoid's
     speed fed forward) ends the move with a tail of about 20 ms into 0.05 deg (measured 18 ms)
     and an overshoot of v/a_motor = 20 deg/s x 18 ms at most (measured 0.057 deg, 0.19 %).
       settled into 0.05 deg within T + 0.06 s: 2.06 s and 2.56 s (measured 2.027 and 2.538 s)
       1.5 s after each target, in the cruise: 5 + 20 (1.0 - d) deg from the start, 24.6..25.0
       deg (measured 24.84; the loop's lag of the ramp, v/a_motor = 0.36 deg, has decayed as
       e^(-Kp t) by then), and 30 - that for move 2: 5.0..5.4 deg (measured 5.175).
     tests/CMakeLists.txt runs it with mistakes that must fail: a 10 % slower profile velocity
     (T = 2.12 s), half the acceleration (T = 2.25 s), the default 2000-line encoder. -->
<test name="canopen_profile_position" graph="three_drives_sim.xml" duration="8">
  <remove component="recorder"/>
  <remove component="trajectory1"/>
  <remove component="trajectory2"/>
  <remove component="trajectory3"/>
  <remove component="drive2"/>
  <remove component="drive3"/>
  <remove component="sim2"/>
  <remove component="sim3"/>
  <set param="drive1.mode" value="profile_position"/>
  <set param="drive1.command_timeout_ms" value="0"/>
  <set param="drive1.profile_velocity" value="20"/>
  <set param="drive1.profile_acceleration" value="40"/>
  <set param="drive1.profile_deceleration" value="40"/>
  <drive topic="drive1/target_deg" field="value" rate="100">
    <value at="1" value="30"/>
    <value at="4" value="-10"/>
  </drive>

  <!-- Enabled by auto_enable (enable has no sample), holding 0, before the first target. -->
  <expect_value topic="drive1/status" field="phase" at="0.99" equals="4" tolerance="0"/>
  <!-- Move 1: 0 to 30 deg. -->
  <expect_value topic="sim1/true_position_deg" field="value" at="2.5" equals="24.8"
                tolerance="0.2"/>
  <expect_settles topic="sim1/true_position_deg" field="value" target="30" band="0.05"
                  within="2.06" from="1" to="4"/>
  <expect_overshoot topic="sim1/true_position_deg" field="value" final="30" max_percent="0.5"
                    from="1" to="4"/>
  <expect_value topic="drive1/status" field="target_reached" at="2.5" equals="0" tolerance="0"/>
  <expect_settles topic="drive1/status" field="target_reached" target="1" band="0" within="2.06"
                  from="1" to="3.99"/>
  <!-- Move 2: 30 to -10 deg. -->
  <expect_value topic="sim1/true_position_deg" field="value" at="5.5" equals="5.2"
                tolerance="0.2"/>
  <expect_settles topic="sim1/true_position_deg" field="value" target="-10" band="0.05"
                  within="2.56" from="4"/>
  <expect_value topic="drive1/status" field="target_reached" at="5.5" equals="0" tolerance="0"/>
  <expect_settles topic="drive1/status" field="target_reached" target="1" band="0" within="2.56"
                  from="4"/>
  <expect_settles topic="drive1/status" field="fault_reason" target="0" band="0" within="0"/>
  <expect_state component="drive1" state="fault" expect="never"/>
</test>
