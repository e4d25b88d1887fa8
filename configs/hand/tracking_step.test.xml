<!-- tracking.xml: the 20 deg step of the lower ring phalanx (0.45 -> 0.799 rad at 1 s; the
     paper's Fig. 5(c)). The feedforward alone puts the phalanx near the reference; the bellows
     are a second-order system with damping ratio 0.5 at 0 Pa (0.42 at the step's 40 kPa), whose
     own step overshoots by exp(-pi z / sqrt(1 - z^2)) = 16.3 % (23 % at 0.42) before the pressure
     loop's lag smooths it: bound 16.3 % (measured 10.5 %). The paper's goal, an error below
     3 deg (0.0524 rad), once settled into that band (measured 0.077 s, bound 0.5 s) and in the
     hold before the step; the steady state within 0.5 deg (the integral removes the residue of
     the fitted curve: gravity, hysteresis). tests/CMakeLists.txt runs it without the derivative
     (kd 0, measured 28 % overshoot) and it must fail.
     The upper thumb phalanx, held at 0.8 rad by its feedforward alone (no sensor): its table
     gives 31.4 kPa there, and coming up from 0 Pa it sits on the lower branch of the hysteresis
     loop, half the loop's width f_h / k(p) = 5e-4 / (0.02 + 2e-7 * 31.4e3) = 0.019 rad below the
     sweeps' mean: bound 0.019 rad (measured 0.0175 below). -->
<test name="hand_tracking_step" graph="tracking.xml" duration="6">
  <drive topic="hand/reference/thumb_upper" field="value" rate="100">
    <value at="0" value="0.8"/>
  </drive>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="0.5" to="0.99"/>
  <expect_overshoot topic="hand/joint_angles" field="rad[8]" final="0.799066" max_percent="16.3"
                    from="1"/>
  <expect_settles topic="hand/joint_angles" field="rad[8]" target="0.799066" band="0.0524"
                  within="0.5" from="1"/>
  <expect_error topic="hand/joint_angles" field="rad[8]" reference_topic="hand/reference/ring_lower"
                reference_field="value" metric="max" max="0.0524" from="1.5"/>
  <expect_value topic="hand/joint_angles" field="rad[8]" at="5.9" equals="0.799066"
                tolerance="0.0087"/>
  <expect_value topic="hand/joint_angles" field="rad[2]" at="5.9" equals="0.8" tolerance="0.019"/>
  <expect_rate topic="hand/setpoints" min_hz="100"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
