<!-- The PneuNet stack's step response: pid.xml with its reference replaced by a step to 45 deg at
     t = 0 (the study's manual gains Kp 1, Ki 2), in lockstep time with the graph's seed (1).
     On the model (pneunet/Actuator's defaults), over the trials of seeds 1 to 12, it overshoots
     2.3 to 14.5 % (8.2 % for seed 1), enters 45 +- 2.25 deg (5 %) after 1.08 to 1.22 s and then
     stays within the sensor noise (0.041 to 0.045 deg mean absolute error). The bounds (20 %,
     1.6 s, 0.07 deg) hold for any of those trials, while a regression in the plant (damping 0.1:
     a limit cycle of +-14 deg) or the controller (kd 0.05 or more: noise through the derivative,
     slower settling) fails. configs/pneunet/README.md says how they were found. -->
<test name="pneunet_step_45" graph="pid.xml" duration="20">
  <remove component="reference"/>
  <remove component="recorder"/>
  <drive topic="reference" field="value"><value at="0" value="45"/></drive>

  <expect_overshoot topic="angle" field="value" final="45" max_percent="20"/>
  <expect_settles topic="angle" field="value" target="45" band="2.25" within="1.6"/>
  <expect_error topic="angle" field="value" reference_topic="reference" metric="mean_abs"
                max="0.07" from="5"/>
  <expect_value topic="true_angle" field="value" at="19.99" equals="45" tolerance="1"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
