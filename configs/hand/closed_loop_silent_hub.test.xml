<!-- closed_loop.xml with the hub silent from 5 s (hand.silent_sensor all): none of the eleven
     IMU samples comes any more, so no finger's filter steps (each steps on the palm's samples)
     and the joint-angle estimate stops too; the controller would go on driving the chambers on
     its last estimate. The interlock (safety.xml) vents them.
     The deadline, in simulated time: the last sample came at 4.99 s; std/Watchdog trips at its
     first step at which that is longer than its timeout (0.1 s) ago, 5.10 s, one period (0.01 s)
     at most after the timeout; hand/safe is then true and the controller, stepping after it in
     the same tick, writes 0 Pa on every channel (within 0.11 s of the silence). The hand takes
     the setpoints at its next 1 kHz step and each chamber vents through the valves' pressure
     loop, rate-limited to 4e6 Pa/s from up to p_max = 2e5 Pa down to 4e6 * tau_p = 1.2e5 Pa
     (0.02 s), then first-order with tau_p = 0.03 s to 2 kPa (2 % of a bar; the pressure sensor's
     noise is 200 Pa): 0.03 ln(1.2e5 / 2e3) = 0.123 s. So every chamber is below 2 kPa within
     0.11 + 0.001 + 0.02 + 0.123 = 0.254 s of the silence, from any pressure: asserted 0.26 s.
     Measured: tripped at 5.10 s, every chamber below 2 kPa by 0.195 s at most.
     Latched: still vented 2.9 s later. tests/CMakeLists.txt runs it with the interlock's timeout
     at 0.5 s, and it must fail. -->
<test name="hand_closed_loop_silent_hub" graph="closed_loop.xml" duration="8">
  <set param="hand.silent_sensor" value="all"/>
  <set param="hand.silent_start" value="5"/>
  <expect_value topic="hand/safe" field="value" at="4.99" equals="0" tolerance="0"/>
  <expect_settles topic="hand/safe" field="value" target="1" band="0" within="0.11" from="5"/>
  <expect_value topic="hand/safe" field="value" at="7.9" equals="1" tolerance="0"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[0]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[0]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[1]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[1]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[2]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[2]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[3]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[3]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[4]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[4]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[5]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[5]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[6]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[6]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[7]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[7]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[8]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[8]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[9]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[9]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[10]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[10]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_settles topic="hand/setpoints" field="gauge_pa[11]" target="0" band="0" within="0.11"
                  from="5"/>
  <expect_settles topic="hand/pressures" field="gauge_pa[11]" target="0" band="2000" within="0.26"
                  from="5"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
