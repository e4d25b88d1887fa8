<!-- Bus-off, restart, verification of every node, no motion before re-enable:
     three_drives_sim.xml with the master's controller going bus-off at 4 s (the virtual bus's
     bus_off_at, on the master's endpoint: it can send nothing, receives nothing). Every drive
     reacts (fault reason BUS_OFF); the drives cannot be commanded, and a simulated iPOS, which
     hears no SYNC, holds the last target it latched (the one sent at 3.99 s) with its position
     loop. restart_after_ms (100 ms) later the master asks the controller to restart; the
     generation counts up and each drive verifies its node from the NMT reset on (phase 1,
     bringing up), then waits in Switched on (phase 3, ready) with its target the actual
     position: auto_enable never acts after a safety reaction. The test enables them at 6 s
     (a rising edge of canopen_demo/enable, its first sample: a false before it would also keep
     auto_enable from enabling the drives after their first bring-up).
     No motion: from 4.4 s (the position loop has closed its following error onto the latched
     target: it decays as e^(-zeta omega_n t), zeta omega_n = a / 2 = 27.4 /s, e^(-11) of the
     0.9 deg lag by then) until the enable at 6 s,
     each true position stays within 0.001 deg of that target, trajectory(3.99 s) rounded to
     whole increments (4 x 500 x 3.7 / 360 per deg):
       drive1: 20 (1 - cos(2 pi 0.1 3.99)) = 36.10616 deg -> 742 inc = 36.09730 deg
       drive2: 15 (1 - cos(2 pi 0.15 3.99)) = 27.21781 deg -> 559 inc = 27.19459 deg
       drive3: 10 (1 - cos(2 pi 0.2 3.99)) = 7.02958 deg -> 144 inc = 7.00541 deg
     while their trajectories move on by 3 to 20 deg. After the enable they track again.
     tests/CMakeLists.txt runs it with restart_after_ms = 0: nobody restarts a virtual bus then,
     and it must fail. -->
<test name="canopen_bus_off" graph="three_drives_sim.xml" duration="8">
  <remove component="recorder"/>
  <set param="master.bus" value="virtual:canopen_demo?bus_off_at=4"/>
  <drive topic="canopen_demo/enable" field="value" rate="100">
    <value at="6" value="1"/>
  </drive>

  <!-- The bus: off once, restarted once at the master's request, generation 1. -->
  <expect_value topic="canopen_demo/bus_health" field="state" at="4.05" equals="3" tolerance="0"/>
  <expect_settles topic="canopen_demo/bus_health" field="state" target="0" band="0" within="0.2"
                  from="4"/>
  <expect_value topic="canopen_demo/bus_health" field="bus_off" at="8" equals="1" tolerance="0"/>
  <expect_value topic="canopen_demo/bus_health" field="restart_requests" at="8" equals="1"
                tolerance="0"/>
  <expect_value topic="canopen_demo/bus_health" field="generation" at="8" equals="1"
                tolerance="0"/>
  <!-- drive1: the bus-off reaction, verified again, ready and still until enabled. -->
  <expect_value topic="drive1/faults" field="reason" at="5.9" equals="4" tolerance="0"/>
  <expect_value topic="drive1/status" field="phase" at="4.3" equals="1" tolerance="0"/>
  <expect_value topic="drive1/status" field="phase" at="5.99" equals="3" tolerance="0"/>
  <expect_value topic="drive1/status" field="fault_reason" at="5.99" equals="0" tolerance="0"/>
  <expect_settles topic="sim1/true_position_deg" field="value" target="36.09730" band="0.001"
                  within="0" from="4.4" to="6"/>
  <expect_settles topic="drive1/status" field="phase" target="4" band="0" within="0.1" from="6"/>
  <!-- drive2: the bus-off reaction, verified again, ready and still until enabled. -->
  <expect_value topic="drive2/faults" field="reason" at="5.9" equals="4" tolerance="0"/>
  <expect_value topic="drive2/status" field="phase" at="4.3" equals="1" tolerance="0"/>
  <expect_value topic="drive2/status" field="phase" at="5.99" equals="3" tolerance="0"/>
  <expect_value topic="drive2/status" field="fault_reason" at="5.99" equals="0" tolerance="0"/>
  <expect_settles topic="sim2/true_position_deg" field="value" target="27.19459" band="0.001"
                  within="0" from="4.4" to="6"/>
  <expect_settles topic="drive2/status" field="phase" target="4" band="0" within="0.1" from="6"/>
  <!-- drive3: the bus-off reaction, verified again, ready and still until enabled. -->
  <expect_value topic="drive3/faults" field="reason" at="5.9" equals="4" tolerance="0"/>
  <expect_value topic="drive3/status" field="phase" at="4.3" equals="1" tolerance="0"/>
  <expect_value topic="drive3/status" field="phase" at="5.99" equals="3" tolerance="0"/>
  <expect_value topic="drive3/status" field="fault_reason" at="5.99" equals="0" tolerance="0"/>
  <expect_settles topic="sim3/true_position_deg" field="value" target="7.00541" band="0.001"
                  within="0" from="4.4" to="6"/>
  <expect_settles topic="drive3/status" field="phase" target="4" band="0" within="0.1" from="6"/>
  <expect_error topic="sim1/true_position_deg" field="value" reference_topic="drive1/target_deg"
                metric="max" max="0.88" from="6.5"/>
  <expect_error topic="sim2/true_position_deg" field="value" reference_topic="drive2/target_deg"
                metric="max" max="0.99" from="6.5"/>
  <expect_error topic="sim3/true_position_deg" field="value" reference_topic="drive3/target_deg"
                metric="max" max="0.88" from="6.5"/>
  <expect_state component="master" state="fault" expect="never"/>
</test>
