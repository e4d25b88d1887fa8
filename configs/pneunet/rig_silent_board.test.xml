<!-- The rig graph (rig.xml) against pneunet_board_sim, the simulated board on a pseudo-terminal,
     on the wall clock: the board stops sending readings at 2 s for 1.5 s (its faults' clock, which
     starts at the driver's first command, sent as the driver connects while the graph starts: so
     the graph's start-up, however slow on a busy machine, does not move the silence in graph time).
     The reference is a step to 45 deg at 0, as in step_45.test.xml.
     What must hold: the loop tracks before the silence; the driver sees the silence, sends the
     safe duty 0 and reports it (health.stale) within its stale_deadline (0.2 s, the default) plus a
     margin; one stale event, no disconnect; tracking again once readings return; no fault.
     Measured on this 2-core machine (8 runs: 5 idle, 3 beside two busy loops): the loop is settled by
     1.5 s (step_45: into 45 +- 2.25 deg after 1.1 to 1.2 s), mean |error| over [1.5, 1.9] s
     0.20 to 0.32 deg, worst 0.30 to 0.71 deg; the board's applied duty within 0.44 to 0.89 % of
     the command (one command per 33 ms PWM period, latched at the next one); stale 0.20 to 0.27 s
     after 2 s (0.23 to 0.38 s beside eight busy loops), and fresh again within 0.06 s (0.16 s) of
     the readings' return. Bounds: tracking 1.5 deg mean and the step test's 2.25 deg band at
     worst, duty within 5 %; stale within 1 s (the deadline plus 0.8 s: the driver's own tests once
     saw 0.49 s under a load average of 5). The board's clock starts when the driver's link thread
     first sends, which on a busy machine may be some 0.1 s after the graph's start: the silence
     then comes that much later in graph time, and the stale and fresh bounds leave 0.5 s for it. -->
<test name="pneunet_rig_silent_board" graph="rig.xml" duration="4.5" clock="wall">
  <launch name="board" program="pneunet_board_sim"
          args="--link {tmp}/board --silent-at 2 --silent-for 1.5" ready="ready on"/>
  <set param="rig.device" value="{tmp}/board"/>
  <remove component="recorder"/>
  <remove component="reference"/>
  <drive topic="reference" field="value" rate="100"><value at="0" value="45"/></drive>

  <!-- Before the silence: tracking, and the command reaching the board. -->
  <expect_error topic="angle" field="value" reference_topic="reference" metric="mean_abs"
                max="1.5" from="1.5" to="1.9"/>
  <expect_error topic="angle" field="value" reference_topic="reference" metric="max"
                max="2.25" from="1.5" to="1.9"/>
  <expect_error topic="applied_duty" field="value" reference_topic="duty" metric="max" max="5"
                from="1.5" to="1.9"/>
  <expect_value topic="rig/health" field="stale_events" at="1.9" equals="0" tolerance="0"/>
  <!-- The silence: duty 0 to the board (health.stale) within the deadline plus a margin. -->
  <expect_settles topic="rig/health" field="stale" target="1" band="0" within="1" from="2"
                  to="3"/>
  <!-- Readings back: fresh again, having counted one stale event and no link loss. -->
  <expect_settles topic="rig/health" field="stale" target="0" band="0" within="0.5" from="3.5"/>
  <expect_value topic="rig/health" field="stale_events" at="4.5" equals="1" tolerance="0"/>
  <expect_value topic="rig/health" field="disconnects" at="4.5" equals="0" tolerance="0"/>
  <expect_value topic="rig/health" field="sequence_gaps" at="4.5" equals="0" tolerance="0"/>
  <expect_state component="rig" state="fault" expect="never"/>
</test>
