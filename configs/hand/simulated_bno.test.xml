<!-- simulated_bno.xml: the simulated BNO055's fusion (the paper's "BNO" baseline) against the true
     orientation, as the mean absolute total error (BROAD's, rad) over [5, 60] s, once the chips
     have started (1 s) and learnt their gyroscope offsets at rest (2 s more).
     The bound at rest, per sensor, from what the chip leaves uncorrected (plugins/hand/bno055/
     README.md, "hand/SimulatedBno055"): the gyroscope offset learnt at rest is quantised to
     1/16 dps, a residual bias up to 5.5e-4 rad/s (1e-4 more from the mean noise over 2 s), which
     Mahony's kp = 0.74 holds at 6.5e-4 / 0.74 = 8.8e-4 rad in inclination and, through the field's
     horizontal part alone (cos^2 64 deg = 0.19 of the correction), at 6.5e-4 / (0.74 * 0.19) =
     4.6e-3 rad in heading; the hard-iron offset is quantised to 1/16 uT, 0.031 uT over the 21 uT
     horizontal field: 1.5e-3 rad of heading; the accelerometer's to 0.01 m/s^2, 0.005 / 9.81 =
     5e-4 rad of tilt. White noise through the filter adds 1e-4 rad (sigma sqrt(kp dt / 2)). Sum
     7.5e-3 rad; asserted 0.012 (0.69 deg) for a margin on the rough gain through the field.
     Measured 0.0013 ... 0.0064 rad. In motion (the upper middle phalanx, 0 ... 1.5 rad at 0.5 Hz):
     the same plus its inertial acceleration taken for tilt, at most (w^2 + alpha) r = (2.4^2 +
     7.4) * 0.02 m = 0.26 m/s^2 at the peaks, 0.027 rad, 2/pi of it on average, which Mahony's
     filter passes at 0.5 Hz with kp / |kp + j 2 pi 0.5| = 0.23: 0.004 rad; 0.0115 in all,
     asserted 0.02 rad, and at least 0.001 (the chip passes no truth
     through: its noise and quantisation show). Measured 0.0088 rad. The paper's BNO055 mean MAE
     is 3.82 deg (Tables 1 and 2; its MEKF's 3.08 and 3.45), of the lower ring phalanx relative
     to the palm against an optical reference: the stand-in fusion on an undisturbed simulated
     field is far better than Bosch's on the real hand, and this test does not claim the
     paper's ordering. tests/CMakeLists.txt runs it with the palm's chip uncalibrated, with the
     thumb's chip started during the hand's release (start_delay 0), and with a gyroscope bias
     on the true motion the restored offsets do not know; each must fail. -->
<test name="hand_simulated_bno" graph="simulated_bno.xml" duration="60">
  <expect_error topic="hand/bno_error/palm" field="value" reference_topic="zero" metric="mean_abs" max="0.012" from="5" to="60"/>
  <expect_error topic="hand/bno_error/thumb_base" field="value" reference_topic="zero" metric="mean_abs" max="0.012" from="5" to="60"/>
  <expect_error topic="hand/bno_error/thumb_lower" field="value" reference_topic="zero" metric="mean_abs" max="0.012" from="5" to="60"/>
  <expect_error topic="hand/bno_error/index_lower" field="value" reference_topic="zero" metric="mean_abs" max="0.012" from="5" to="60"/>
  <expect_error topic="hand/bno_error/index_upper" field="value" reference_topic="zero" metric="mean_abs" max="0.012" from="5" to="60"/>
  <expect_error topic="hand/bno_error/middle_lower" field="value" reference_topic="zero" metric="mean_abs" max="0.012" from="5" to="60"/>
  <expect_error topic="hand/bno_error/ring_lower" field="value" reference_topic="zero" metric="mean_abs" max="0.012" from="5" to="60"/>
  <expect_error topic="hand/bno_error/ring_upper" field="value" reference_topic="zero" metric="mean_abs" max="0.012" from="5" to="60"/>
  <expect_error topic="hand/bno_error/little_lower" field="value" reference_topic="zero" metric="mean_abs" max="0.012" from="5" to="60"/>
  <expect_error topic="hand/bno_error/little_upper" field="value" reference_topic="zero" metric="mean_abs" max="0.012" from="5" to="60"/>
  <expect_error topic="hand/bno_error/middle_upper" field="value" reference_topic="zero" metric="mean_abs" min="0.001" max="0.02" from="5" to="60"/>
  <!-- One sample per 10 ms from NDOF's first (1.01 s). -->
  <expect_rate topic="hand/bno_fusion/middle_upper" min_hz="100" from="1.01" to="60"/>
  <expect_rate topic="hand/bno/palm" min_hz="100" from="1.01" to="60"/>
  <expect_rate topic="hand/bno_error/little_upper" min_hz="100" from="1.01" to="60"/>
  <expect_state component="bno_palm" state="fault" expect="never"/>
  <expect_state component="bno_middle_upper" state="fault" expect="never"/>
</test>
