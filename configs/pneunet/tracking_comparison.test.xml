<!-- Each controller variant tracks 0.05 Hz better than 2 Hz (the PneuNet study, Figs. 7-10): six
     stacks in one lockstep run (tracking_comparison.xml: pid, piecewise and fuzzy PID with the
     study's manual gains, each on its own simulated actuator, on a 0.05 Hz and on a 2 Hz
     reference 45 +- 30 deg), metric (7) over 5-45 s (two periods of the slow reference).
     Measured over seeds 1 to 6: 0.05 Hz 1.35 to 2.09 deg, 2 Hz 20.05 to 22.36 deg. The bounds,
     at most 3 deg at 0.05 Hz and at least 15 deg at 2 Hz, hold for any of those trials with room,
     and together say that the slow reference is tracked better; a controller that stopped
     tracking (3 deg exceeded) or a plant that stopped lagging (below 15 deg at 2 Hz) fails. -->
<test name="pneunet_tracking_comparison" graph="tracking_comparison.xml" duration="45">
  <expect_error topic="angle_pid_slow" field="value" reference_topic="reference_pid_slow"
                metric="mean_abs" max="3" from="5" to="45"/>
  <expect_error topic="angle_pid_fast" field="value" reference_topic="reference_pid_fast"
                metric="mean_abs" min="15" from="5" to="45"/>
  <expect_error topic="angle_piecewise_slow" field="value" reference_topic="reference_piecewise_slow"
                metric="mean_abs" max="3" from="5" to="45"/>
  <expect_error topic="angle_piecewise_fast" field="value" reference_topic="reference_piecewise_fast"
                metric="mean_abs" min="15" from="5" to="45"/>
  <expect_error topic="angle_fuzzy_slow" field="value" reference_topic="reference_fuzzy_slow"
                metric="mean_abs" max="3" from="5" to="45"/>
  <expect_error topic="angle_fuzzy_fast" field="value" reference_topic="reference_fuzzy_fast"
                metric="mean_abs" min="15" from="5" to="45"/>
</test>
