<!-- open_loop.xml at 500 g: the motor loops, the kinematics and the plant's static gain.
     The motor loops: motor 1's target jumps from 0 to 61.46 deg at 4 s (15 deg of inclination
     towards cable 1). Eq. 5 on eq. 4 has 60 deg of phase margin at 12 rad/s without delay; the
     CANopen cycle adds about 25 ms of dead time (the velocity target latched at the next SYNC,
     the position read from the TPDO of the previous one), 12 rad/s x 0.025 s = 17 deg of phase,
     and the FOPI's proportional kick on a step reference adds overshoot: measured 44 %,
     into +-2 % after 0.79 s. The bounds (50 %, 1 s) are those measurements with room for
     nothing else. The kinematics: the encoders' forward kinematics must give the 15 deg the
     inverse kinematics was asked for (within 0.05 deg, the motor loops' remaining error), at
     orientation 0. The plant: at 500 g the spring bends to kn x 15 deg, eq. 17's kn 0.65 (9.75
     deg; measured 9.66), within 0.5 deg. No drive faults, the interlock never trips.
     tests/CMakeLists.txt runs it at 0 g, where the neck bends much less, and it must fail. -->
<test name="neck_open_loop" graph="open_loop.xml" duration="8">
  <remove component="recorder"/>
  <expect_settles topic="motor1/position_deg" field="value" target="61.4636" band="1.23"
                  within="1.0" from="4"/>
  <expect_overshoot topic="motor1/position_deg" field="value" max_percent="50" final="61.4636"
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
