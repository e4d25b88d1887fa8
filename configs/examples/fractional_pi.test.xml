<!-- Integration test of fractional_pi.xml: the fractional-order loop follows the exact
     continuous-time response of C G / (1 + C G) to the unit step at 1 s, and settles with no
     steady-state error. Run: plexus test THIS_FILE

     - The exact response y(t) of the continuous loop (Talbot inversion, plugins/std/fractional_pi
       loop_analysis.h, ClosedLoopStepResponse) 1, 4 and 9 s after the step: 0.624595, 0.930159,
       0.978790. The sampled loop at 40 Hz with a memory of 400 samples lies within 0.00978 of it
       over the whole response (the sampling floor measured in plugins/std/fractional_pi/README.md,
       "Choosing the defaults"): the tolerance is 0.011.
     - The exact loop still lacks 2.1 % 9 s after the step and 0.9 % after 19 s (its t^-0.9 tail); after its 10 s
       memory the split integrator closes the error like an integer PI: within 0.2 % from 21 s on
       (0.14 % measured).
     - The command stays far inside +-10 (at most kp + the integral's 1 / 0.65), so the limits
       never act. A ki 10 % higher moves y(2 s) by 0.036, lambda 1 (an ordinary PI with the
       same gains) y(5 s) by 0.047, a memory of 10 samples y(5 s) by 0.053: each fails, and
       tests/CMakeLists.txt runs this file with each and requires it to. (kp 10 % off does not:
       at 1 rad/s kp is a fifth of the controller's gain.) -->
<test name="fractional_pi" graph="fractional_pi.xml" duration="30">
  <expect_value topic="plant_output" field="value" at="2" equals="0.624595" tolerance="0.011"/>
  <expect_value topic="plant_output" field="value" at="5" equals="0.930159" tolerance="0.011"/>
  <expect_value topic="plant_output" field="value" at="10" equals="0.978790" tolerance="0.011"/>
  <expect_overshoot topic="plant_output" field="value" final="1" max_percent="1"/>
  <expect_error topic="plant_output" field="value" reference_topic="setpoint" metric="max"
                max="0.002" from="21" to="30"/>
  <expect_rate topic="command" min_hz="40"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
