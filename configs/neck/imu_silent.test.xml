<!-- closed_loop.xml with the tip's IMU falling silent at 8 s (plant.imu_silent_at): the
     inclination stops coming, the interlock trips after its 0.1 s timeout (at its next 10 ms
     step) and all three drives are in Quick stop active (state 5), holding, with fault reason 8
     (quick stop input) within 0.1 + 0.01 + 0.06 s (the interlock's timeout and period, then the
     drives' reaction as in configs/canopen/interlock.test.xml); the motors stand still. Before
     8 s nothing trips. tests/CMakeLists.txt runs it with the interlock's timeout at 0.5 s, and it
     must fail. -->
<test name="neck_imu_silent" graph="closed_loop.xml" duration="10">
  <remove component="recorder"/>
  <set param="plant.imu_silent_at" value="8"/>
  <expect_value topic="neck/quick_stop" field="value" at="7.99" equals="0" tolerance="0"/>
  <expect_settles topic="neck/quick_stop" field="value" target="1" band="0" within="0.11"
                  from="8"/>
  <expect_settles topic="drive1/status" field="state" target="5" band="0" within="0.17" from="8"/>
  <expect_settles topic="drive2/status" field="state" target="5" band="0" within="0.17" from="8"/>
  <expect_settles topic="drive3/status" field="state" target="5" band="0" within="0.17" from="8"/>
  <expect_value topic="drive1/status" field="fault_reason" at="9.9" equals="8" tolerance="0"/>
  <expect_settles topic="sim1/true_velocity_rpm" field="value" target="0" band="0.01"
                  within="0.5" from="8"/>
</test>
