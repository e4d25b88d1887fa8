<!-- Each controller variant tracks 0.05 Hz better than 2 Hz (the PneuNet study, Figs. 7-10): six
     stacks in one lockstep run (tracking_comparison.xml: pid, piecewise and fuzzy PID with the
     study's manual gains, each on its own simulated actuator, on a 0.05 Hz and on a 2 Hz
     reference 45 +- 30 deg), metric (7) over 5-45 s (two periods of the slow reference).
     Measured over seeds 1 to 6: 0.05 Hz 1.35 to 2.09 deg, 2 Hz 20.05 to 22.36 deg. The bounds,
     at most 3 deg at 0.05 Hz and at least 15 deg at 2 Hz, hold for any of those trials with room,
     and together say that the slow reference is tracked better; a controller that stopped
     tracking (3 deg exceeded) or a plant that stopped lagging (below 15 deg at 2 Hz) fails.

     Those bounds hold for every variant and any gains near the study's, so they cannot tell the
     variants or their gains apart; the assertions after them can, for the graph's seed (1; the
     run is deterministic). The actuator has no closed form, so these bounds are the measured
     values with a margin smaller than what a change of variant or gain moves them by:
     - Where the schedules differ. Piecewise holds Ki 5 on r in [60, 90] and Ki 1 on [0, 30];
       fuzzy interpolates between the midpoints (Ki 2 at 45, 5 at 75; 1 at 15, 2 at 45), so on
       [60, 75] it integrates more slowly and on [15, 30] faster. The slow reference
       45 + 30 sin(2 pi 0.05 t) is in [60, 75] over [21.67, 28.33] s and in [15, 30] over
       [11.67, 18.33] s: there piecewise tracks better (0.834 deg against fuzzy's 0.896) and
       worse (1.481 against 1.370), 7 to 8 % apart, the same way round for seeds 1 to 6. The
       bounds (0.865, 1.425) lie between the two: giving either stack the other schedule fails
       two assertions.
     - The gains. Each stack's metric over [5, 45] s within +-10 % (0.05 Hz) and +-4 % (2 Hz) of
       seed 1's value (pid 1.777 and 20.38, piecewise 1.612 and 22.07, fuzzy 1.547 and 21.93
       deg): twice kp (or kp_schedule) moves them by +9 % to +80 % (pid 2.95 and 22.27), out of
       the bands. Other seeds are other rigs and land elsewhere (see the seeds above), which is
       why the bands hold for this seed only.
     tests/CMakeLists.txt runs this file with the schedules swapped and with kp doubled, and
     requires it to fail. -->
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
  <!-- The schedules told apart, where they differ (r in [60, 75], then in [15, 30]) -->
  <expect_error topic="angle_piecewise_slow" field="value" reference_topic="reference_piecewise_slow"
                metric="mean_abs" max="0.865" from="21.67" to="28.33"/>
  <expect_error topic="angle_fuzzy_slow" field="value" reference_topic="reference_fuzzy_slow"
                metric="mean_abs" min="0.865" from="21.67" to="28.33"/>
  <expect_error topic="angle_piecewise_slow" field="value" reference_topic="reference_piecewise_slow"
                metric="mean_abs" min="1.425" from="11.67" to="18.33"/>
  <expect_error topic="angle_fuzzy_slow" field="value" reference_topic="reference_fuzzy_slow"
                metric="mean_abs" max="1.425" from="11.67" to="18.33"/>
  <!-- The gains: each stack near seed 1's value -->
  <expect_error topic="angle_pid_slow" field="value" reference_topic="reference_pid_slow"
                metric="mean_abs" min="1.6" max="1.95" from="5" to="45"/>
  <expect_error topic="angle_pid_fast" field="value" reference_topic="reference_pid_fast"
                metric="mean_abs" min="19.57" max="21.2" from="5" to="45"/>
  <expect_error topic="angle_piecewise_slow" field="value" reference_topic="reference_piecewise_slow"
                metric="mean_abs" min="1.45" max="1.77" from="5" to="45"/>
  <expect_error topic="angle_piecewise_fast" field="value" reference_topic="reference_piecewise_fast"
                metric="mean_abs" min="21.19" max="22.95" from="5" to="45"/>
  <expect_error topic="angle_fuzzy_slow" field="value" reference_topic="reference_fuzzy_slow"
                metric="mean_abs" min="1.39" max="1.7" from="5" to="45"/>
  <expect_error topic="angle_fuzzy_fast" field="value" reference_topic="reference_fuzzy_fast"
                metric="mean_abs" min="21.06" max="22.81" from="5" to="45"/>
</test>
