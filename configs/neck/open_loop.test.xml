<!-- open_loop.xml at 500 g: the motor loops, the kinematics and the plant's static gain.
     The motor loops: motor 1's target jumps from 0 to 61.46 deg at 4 s (15 deg of inclination
     towards cable 1). The bounds come from the model: eq. 5 on eq. 4 in continuous time (the
     exact step response, inverse Laplace by Talbot's method) overshoots 17.3 % and settles into
     2 % in 0.78 s without delay; the CANopen cycle adds a dead time of 3.5 SYNC periods (the
     velocity target latched at the next SYNC, the position read from the previous SYNC's TPDO,
     the executor's one-tick order, the controller's zero-order hold), 35 ms at 100 Hz, with
     which the same exact computation gives 44.2 % and 0.80 s (51.0 % and 0.81 s for 40 ms).
     Measured: 43.8 % and 0.80 s; at a 200 Hz SYNC the same loop measures 25.8 % (model with
     17.5 ms: 25 %). Asserted: at most 47 % and 0.85 s. The kinematics: the encoders' forward
     kinematics must give the 15 deg the inverse kinematics was asked for (within 0.05 deg, the
     motor loops' remaining error), at orientation 0. The plant: at 500 g the spring bends to kn
     x 15 deg, eq. 17's kn 0.65 (9.75 deg; measured 9.66), within 0.5 deg. No drive faults, the
     interlock never trips.
     tests/CMakeLists.txt runs it at 0 g, where the neck bends much less, and with motor 1's ki
     raised to 7 (58 % overshoot); both must fail. -->
<test name="neck_open_loop" graph="open_loop.xml" duration="8">
  <remove component="recorder"/>
  <expect_settles topic="motor1/position_deg" field="value" target="61.4636" band="1.23"
                  within="0.85" from="4"/>
  <expect_overshoot topic="motor1/position_deg" field="value" max_percent="47" final="61.4636"
                    from="4"/>
  <expect_value topic="neck/kinematic_inclination" field="value" at="7.9" equals="15"
                tolerance="0.05"/>
  <expect_value topic="plant/true_inclination_deg" field="value" at="7.9" equals="9.75"
                tolerance="0.5"/>
  <expect_value topic="neck/quick_stop" field="value" at="7.9" equals="0" tolerance="0"/>
  <expect_settles topic="drive1/status" field="fault_reason" target="0" band="0" within="0"/>
  <expect_settles topic="drive2/status" field="fault_reason" target="0" band="0" within="0"/>
  <expect_settles topic="drive3/status" field="fault_reason" target="0" band="0" within="0"/>
</test>
