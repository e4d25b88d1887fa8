<!-- identification.xml at 500 g (eq. 17's nominal payload): the RLS estimates at the end of the
     0-10 deg ramp (13.9 s) must land near eq. 17's kn 0.65 and tau 0.156 s.
     Gain: the simulated neck is identified so that its static gain at 500 g is 0.65 (its README:
     0.648 at 10 deg); the RLS reads 0.634 at 13.9 s, the gain falling slightly with inclination.
     Asserted 0.65 +- 0.05: room for that and for the IMU's bias, not for a neighbouring payload
     (0.51 at 200 g, 0.83 at 800 g).
     Time constant: the RLS fits one lag to the whole chain from the command to the IMU's
     estimate, and that chain is slower on a ramp than the plant alone: measured 0.30 s at 13.9 s
     with y = neck/inclination, but 0.03 s with y = the plant's true inclination, so most of it is
     the attitude filter's (orientation/Mahony) lag and bias against the slow bend, not the
     spring; the paper's IMU chain had a filter too. Asserted 0.25 +- 0.1 s, from eq. 17's 0.156
     (nothing here is faster than the plant's own step fit) to the measured 0.30 with 0.05 of room.
     tests/CMakeLists.txt runs it at 0 g, where the gain is 0.45, and it must fail. -->
<test name="neck_identification" graph="identification.xml" duration="14">
  <remove component="recorder"/>
  <expect_value topic="neck/identified_gain" field="value" at="13.9" equals="0.65"
                tolerance="0.05"/>
  <expect_value topic="neck/identified_time_constant" field="value" at="13.9" equals="0.25"
                tolerance="0.1"/>
  <expect_value topic="neck/quick_stop" field="value" at="13.9" equals="0" tolerance="0"/>
</test>
