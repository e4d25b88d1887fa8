<!-- estimation.xml: the hand's estimation (five orientation/FingerMekf, hand/JointAngles) on the
     simulated hand in motion (seven chambers on sines, the upper middle phalanx's 0.5 bar step at
     0.5 s), against the simulated truth from 1 s (after the filters' first second: QUEST's start
     is exact up to the sensors' noise, and the step's transient is over).
     Bounds: each DOF's joint angle within 3 deg (0.052 rad) of the true angle at every sample,
     the paper's tracking goal, which an estimate that feeds the tracking must beat; 1.5 deg
     (0.026 rad) on average. Each sensor's orientation error (the angle of the rotation from the
     truth) 1.5 deg on average: the paper's mean MAE is 3.1 to 3.5 deg on its BNO055s, and the
     simulated IMUs are cleaner (white noise, a constant 0.002 rad/s gyroscope bias, an
     undisturbed field). Measured (seed 0): joint angles at most 0.0357 rad (2.0 deg,
     middle_upper) and 0.0034 to 0.0145 rad on average; orientation MAE 0.0038 (middle_upper)
     to 0.0152 rad (middle_lower), 0.22 to 0.87 deg.
     Seen to fail: with joint_angles.zero_angles_rad all 0 the thumb's swivel is 60 deg off. -->
<test name="hand_estimation" graph="estimation.xml" duration="20">
  <!-- thumb_swivel -->
  <expect_error topic="hand/joint_angles" field="rad[0]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[0]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <!-- thumb_lower -->
  <expect_error topic="hand/joint_angles" field="rad[1]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[1]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <!-- index_swivel -->
  <expect_error topic="hand/joint_angles" field="rad[3]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[3]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <!-- index_lower -->
  <expect_error topic="hand/joint_angles" field="rad[4]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[4]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <!-- index_upper -->
  <expect_error topic="hand/joint_angles" field="rad[5]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[5]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <!-- middle_lower -->
  <expect_error topic="hand/joint_angles" field="rad[6]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[6]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <!-- middle_upper -->
  <expect_error topic="hand/joint_angles" field="rad[7]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[7]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <!-- ring_lower -->
  <expect_error topic="hand/joint_angles" field="rad[8]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[8]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <!-- ring_upper -->
  <expect_error topic="hand/joint_angles" field="rad[9]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[9]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <!-- little_lower -->
  <expect_error topic="hand/joint_angles" field="rad[10]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[10]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <!-- little_upper -->
  <expect_error topic="hand/joint_angles" field="rad[11]"
                reference_topic="hand/true_joint_angles" metric="max" max="0.052" from="1"
                to="20"/>
  <expect_error topic="hand/joint_angles" field="rad[11]"
                reference_topic="hand/true_joint_angles" metric="mean_abs" max="0.026"
                from="1" to="20"/>
  <expect_error topic="hand/error/palm" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_error topic="hand/error/thumb_base" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_error topic="hand/error/thumb_lower" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_error topic="hand/error/index_lower" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_error topic="hand/error/index_upper" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_error topic="hand/error/middle_lower" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_error topic="hand/error/middle_upper" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_error topic="hand/error/ring_lower" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_error topic="hand/error/ring_upper" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_error topic="hand/error/little_lower" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_error topic="hand/error/little_upper" field="value" reference_topic="hand/zero"
                metric="mean_abs" max="0.026" from="1" to="20"/>
  <expect_rate topic="hand/joint_angles" min_hz="100" from="1" to="20"/>
</test>
