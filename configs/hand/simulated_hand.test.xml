<!-- simulated_hand.xml: the upper middle phalanx's steady state under 0.5 bar against the
     bellows equation th_ss = th0 + a p / (k0 + k1 p) = 6.3e-7 * 5e4 / (0.02 + 2e-7 * 5e4) =
     1.05 rad (the defaults; plugins/hand/simulated_hand/README.md). The equation leaves out
     gravity and the hysteresis: the phalanx's weight about its joint is at most m g L/2 =
     0.015 * 9.80665 * 0.019 = 2.8e-3 N m, the play element's slip torque 5e-4 N m; over k(p) =
     0.03 N m/rad they shift the angle by at most 0.093 and 0.017 rad: asserted within 0.11 rad.
     Measured: 1.074 rad at 3.9 s. Before the step the angle is the gravity sag alone, flexion
     palm down, between 0 and m g L/2 / k0 = 0.14 rad (measured 0.119). The IMUs at 100 Hz and
     the truth at 1 kHz. tests/CMakeLists.txt runs it with a 1 bar step (th_ss 1.575 rad),
     and it must fail. -->
<test name="hand_simulated_hand" graph="simulated_hand.xml" duration="4">
  <expect_value topic="hand/true_joint_angles" field="rad[7]" at="3.9" equals="1.05"
                tolerance="0.11"/>
  <expect_value topic="hand/true_joint_angles" field="rad[7]" at="0.45" equals="0.07"
                tolerance="0.07"/>
  <expect_value topic="hand/pressures" field="gauge_pa[7]" at="3.9" equals="50000"
                tolerance="1000"/>
  <expect_rate topic="hand/imu/middle_upper" min_hz="100"/>
  <expect_rate topic="hand/truth/ring_lower" min_hz="100"/>
  <expect_rate topic="hand/true_joint_angles" min_hz="1000"/>
</test>
