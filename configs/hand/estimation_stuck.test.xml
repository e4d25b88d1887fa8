<!-- estimation.xml with the upper ring phalanx's sensor stuck from 5 s to 10 s (hand/SimulatedHand's
     stuck_*): every sample of the window carries the bytes of the 4.99 s one, with its own stamp,
     as a BNO055 whose registers stopped updating behind a hub that stamps its reads, while the
     lower ring joint swings the phalanx through its 0.35 Hz pressure sine.
     The paper's criteria (1)-(5) pass such a sensor: its frozen rate has no jump and is in range,
     its frozen specific force has g's norm, and its field is repeated, so merely unused. With
     them alone (tests/CMakeLists.txt: ring_mekf.stuck_samples=100000, which must fail) the
     filter integrates the frozen rate for 5 s: the phalanx's estimate and its joint angle reach
     69 deg of error, still 33 deg from 10.5 s (7 deg on average), and every assertion on the
     check's decisions and on the errors fails (12 of 18).
     FingerMekf's stuck check (plugins/orientation/README.md, "FingerMekf"; not the paper's)
     refuses a sensor whose gyroscope and accelerometer repeat bit for bit in stuck_samples (4)
     samples in a row: the samples of 5.00 and 5.01 s (2 and 3 in a row) pass, those from 5.02 s
     to 9.99 s are refused, 498, and none after; no other sensor of the finger is. Its gyroscope
     refused, the phalanx takes the lower phalanx's rate (the gyroscope rule, 498 substitutions
     besides the one before the window), which misses only the upper joint's own rate: the
     estimated joint angle holds its value at the fault. Bound while stuck: the true upper joint,
     held by its bellows, moves only as the gravity torque on it changes with the lower joint's
     swing, 2.4 deg over the window (the model's truth, palm_down); the lower phalanx's own
     error, whose measurement corrections the borrowed rate does not carry, 1.5 deg on average
     (estimation.test.xml); and 0.3 deg at the fault: 4.2 deg, asserted 4 deg (0.07 rad) for the
     joint angle and the sensor's orientation. Measured 2.96 deg and 3.08 deg at most.
     Recovery: the borrowed rate is known to 1 rad/s only (substituted_gyr_std_rad_s), so the
     covariance has grown to about 13 deg per axis when the sensor is back, and its first
     accelerometer and field corrections take nearly all their innovation: from 10.5 s the joint
     angle and the orientation are within estimation.test.xml's bounds again (3 deg at every
     sample, 1.5 deg on average; measured 0.41 deg and 0.82 deg at most, 0.27 deg on average). -->
<test name="hand_estimation_stuck" graph="estimation.xml" duration="15">
  <set param="hand.stuck_sensor" value="ring_upper"/>
  <set param="hand.stuck_start" value="5"/>
  <set param="hand.stuck_duration" value="5"/>
  <!-- (a) which check, from when, how many: checks index 2 is the upper phalanx, 1 the lower. -->
  <expect_value topic="hand/checks/ring" field="stuck_updates[2]" at="5.015" equals="0"
                tolerance="0"/>
  <expect_value topic="hand/checks/ring" field="stuck[2]" at="5.015" equals="0" tolerance="0"/>
  <expect_value topic="hand/checks/ring" field="stuck[2]" at="5.025" equals="1" tolerance="0"/>
  <expect_value topic="hand/checks/ring" field="stuck_updates[2]" at="5.025" equals="1"
                tolerance="0"/>
  <expect_value topic="hand/checks/ring" field="stuck[2]" at="9.995" equals="1" tolerance="0"/>
  <expect_value topic="hand/checks/ring" field="stuck[2]" at="10.005" equals="0" tolerance="0"/>
  <expect_value topic="hand/checks/ring" field="stuck_updates[2]" at="14.9" equals="498"
                tolerance="0"/>
  <expect_value topic="hand/checks/ring" field="rate_substitutions[2]" at="14.9" equals="499"
                tolerance="0"/>
  <expect_value topic="hand/checks/ring" field="stuck_updates[1]" at="14.9" equals="0"
                tolerance="0"/>
  <expect_value topic="hand/checks/ring" field="stuck_updates[0]" at="14.9" equals="0"
                tolerance="0"/>
  <expect_value topic="hand/diagnostics/ring_upper" field="gyroscope_used" at="7" equals="0"
                tolerance="0"/>
  <expect_value topic="hand/diagnostics/ring_upper" field="accelerometer_used" at="7" equals="0"
                tolerance="0"/>
  <expect_value topic="hand/diagnostics/ring_upper" field="accelerometer_used" at="12" equals="1"
                tolerance="0"/>
  <!-- (b) while stuck. -->
  <expect_error topic="hand/joint_angles" field="rad[9]" reference_topic="hand/true_joint_angles"
                metric="max" max="0.07" from="5" to="10"/>
  <expect_error topic="hand/error/ring_upper" field="value" reference_topic="hand/zero"
                metric="max" max="0.07" from="5" to="10"/>
  <!-- (c) after. -->
  <expect_error topic="hand/joint_angles" field="rad[9]" reference_topic="hand/true_joint_angles"
                metric="max" max="0.052" from="10.5" to="15"/>
  <expect_error topic="hand/error/ring_upper" field="value" reference_topic="hand/zero"
                metric="max" max="0.052" from="10.5" to="15"/>
  <expect_error topic="hand/joint_angles" field="rad[9]" reference_topic="hand/true_joint_angles"
                metric="mean_abs" max="0.026" from="10.5" to="15"/>
</test>
