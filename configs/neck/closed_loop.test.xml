<!-- closed_loop.xml at 500 g (eq. 17's nominal payload): the IMU loop of eq. 18 brings the
     measured inclination to the 15 deg target with zero steady-state error. The fractional
     integral (s^-0.9) closes the last percent slowly: measured 14.39 deg at 10 s, 14.95 at 20 s,
     15.00 from 25 s; asserted within 0.05 deg at 29.9 s, and no overshoot beyond 2 % (measured
     none: with 100 deg of phase margin the design is heavily damped on this plant). The motor
     level works harder than the kinematics says (the command settles near 23.7 deg: the plant's
     kn 0.65). No drive faults, the interlock never trips.
     tests/CMakeLists.txt runs it with the integral gain 0 (a proportional loop keeps an error),
     and it must fail. -->
<test name="neck_closed_loop" graph="closed_loop.xml" duration="30">
  <remove component="recorder"/>
  <expect_value topic="neck/inclination" field="value" at="29.9" equals="15" tolerance="0.05"/>
  <expect_overshoot topic="neck/inclination" field="value" max_percent="2" final="15" from="4"/>
  <expect_value topic="neck/quick_stop" field="value" at="29.9" equals="0" tolerance="0"/>
  <expect_settles topic="drive1/status" field="fault_reason" target="0" band="0" within="0"/>
  <expect_settles topic="drive2/status" field="fault_reason" target="0" band="0" within="0"/>
  <expect_settles topic="drive3/status" field="fault_reason" target="0" band="0" within="0"/>
</test>
