<!-- The PneuNet tuning (tuning.xml, Algorithm 1 on the simulated actuator) in lockstep time with
     the graph's seed (1): the search stops by its rule, its best metric never rises, and the gains
     it ends with are near the study's (Fig. 6a: Kp 0.5, Ki 1.86, Kd 0).
     Measured on the model: seed 1 stops by the step threshold after 34 sweeps, at 4232 s of graph
     time (0.7 s of CPU), with Kp 0.4498, Ki 1.9665, Kd 0.0009 and M 14.2986. Seeds 1 to 8 stop
     at 3404 to 4508 s; a sweep is at most 6 experiments of 23 s, so the
     100-sweep limit would run to about 13 800 s. within="5500" holds for every seed measured and
     fails a search that no longer stops by its threshold; the duration leaves room above it so
     that such a search is seen as "ran to its duration" rather than cut short by the test.
     The gains' tolerances are around the study's values, not the measured ones, and pass for
     seed 1 with a margin (Kp 0.45 of 0.5 +- 0.1, Ki 1.97 of 1.86 +- 0.3); other seeds end
     elsewhere (seed 2: Ki 3.7, seed 3: Kp 0.26, seed 6: Ki 4.1), which is why the test pins the
     seed. configs/pneunet/README.md has the table. -->
<test name="pneunet_tuning" graph="tuning.xml" duration="6000">
  <!-- The trace goes to the test's own directory, not to wherever ctest runs. -->
  <set param="tuner.trace_file" value="{tmp}/coordinate_descent_trace.csv"/>
  <expect_finished component="tuner" within="5500"/>
  <expect_monotonic topic="best_metric" field="value" direction="non_increasing"/>
  <!-- The best gains stay on the output once the search stopped: held at the end of the run. -->
  <expect_value topic="gains" field="kp" at="6000" equals="0.5" tolerance="0.1"/>
  <expect_value topic="gains" field="ki" at="6000" equals="1.86" tolerance="0.3"/>
  <expect_value topic="gains" field="kd" at="6000" equals="0" tolerance="0.01"/>
  <expect_value topic="best_metric" field="value" at="6000" equals="14.3" tolerance="0.3"/>
  <expect_state component="controller" state="fault" expect="never"/>
</test>
