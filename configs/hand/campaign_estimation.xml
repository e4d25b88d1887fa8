<!-- The hand campaign's estimation runs (tools/hand_campaign/README.md): the paper's Test Rows 1
     and 2 on the lower ring phalanx r_1. The simulated hand (ideal IMU samples: the chips add
     their own noise, as simulated_bno.xml does) with the chips of simulated_sensors.xml (the
     campaign removes the eight it does not read), the ring finger's two chambers on sines of
     0.2-0.7 bar (0.4 and 0.55 Hz; the paper does not say how it moved the hand), and a magnetic
     disturbance of 30 uT on the lower ring phalanx for 10 s from 20 s (a stand-in for the real
     hand's steel and valves; 0 turns it off). On the chips' `imu` samples, seven
     orientation/FingerMekf of the ring finger: every check (ring_mekf), none (ring_mekf_unchecked:
     Test Row 1), and each of criteria (1)-(5) off alone (ring_mekf_calib2 ... no5). Each filter's and
     the chip fusion's error against the phalanx's truth (orientation/OrientationError, rad) on
     hand/campaign_error/<filter> and hand/campaign_error/bno; "zero" is the reference the MAE is
     taken against.
     Run: plexus run configs/hand/campaign_estimation.xml --sim --duration 70 --output-dir out/e -->
<graph name="hand_campaign_estimation">
  <component name="ring_lower_setpoint" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="45000"/>
    <param name="amplitude" value="25000"/>
    <param name="frequency" value="0.4"/>
    <output port="y" topic="hand/setpoint/ring_lower"/>
  </component>
  <component name="ring_upper_setpoint" type="std/SignalSource" rate="100">
    <param name="waveform" value="sine"/>
    <param name="offset" value="45000"/>
    <param name="amplitude" value="25000"/>
    <param name="frequency" value="0.55"/>
    <param name="phase" value="1.0"/>
    <output port="y" topic="hand/setpoint/ring_upper"/>
  </component>
  <component name="hand" type="hand/SimulatedHand" rate="1000">
    <param name="placement" value="palm_down"/>
    <param name="gyro_noise" value="0"/>
    <param name="accel_noise" value="0"/>
    <param name="magnetometer_noise" value="0"/>
    <param name="gyro_bias" value="0"/>
    <param name="accel_bias" value="0"/>
    <param name="disturbance_sensor" value="ring_lower"/>
    <param name="disturbance_field" value="[30, 0, 0]"/>
    <param name="disturbance_start" value="20"/>
    <param name="disturbance_duration" value="10"/>
    <input port="setpoint_ring_lower" topic="hand/setpoint/ring_lower"/>
    <input port="setpoint_ring_upper" topic="hand/setpoint/ring_upper"/>
    <output port="joint_angles" topic="hand/true_joint_angles"/>
    <output port="imu_palm" topic="hand/imu/palm"/>
    <output port="imu_thumb_base" topic="hand/imu/thumb_base"/>
    <output port="imu_thumb_lower" topic="hand/imu/thumb_lower"/>
    <output port="imu_index_lower" topic="hand/imu/index_lower"/>
    <output port="imu_index_upper" topic="hand/imu/index_upper"/>
    <output port="imu_middle_lower" topic="hand/imu/middle_lower"/>
    <output port="imu_middle_upper" topic="hand/imu/middle_upper"/>
    <output port="imu_ring_lower" topic="hand/imu/ring_lower"/>
    <output port="imu_ring_upper" topic="hand/imu/ring_upper"/>
    <output port="imu_little_lower" topic="hand/imu/little_lower"/>
    <output port="imu_little_upper" topic="hand/imu/little_upper"/>
    <output port="truth_palm" topic="hand/truth/palm"/>
    <output port="truth_ring_lower" topic="hand/truth/ring_lower"/>
  </component>
  <include file="simulated_sensors.xml"/>
  <!-- Every check (Test Row 2), criterion (1) passing as on the paper's fully calibrated sensors:
       the simulated chip, like the real one, reports CALIB_STAT 0 after its offsets are restored
       and raises it only by calibrating again (at rest, six faces, the field's octants), which a
       moving finger never completes; at FingerMekf's default of 2 the check refuses every
       measurement (ring_mekf_calib2). -->
  <component name="ring_mekf" type="orientation/FingerMekf">
    <param name="min_calibration" value="0"/>
    <input port="imu_palm" topic="hand/bno/palm"/>
    <input port="imu_lower" topic="hand/bno/ring_lower"/>
    <input port="imu_upper" topic="hand/bno/ring_upper"/>
    <output port="estimate_palm" topic="hand/campaign_estimate/ring_mekf_palm"/>
    <output port="estimate_lower" topic="hand/campaign_estimate/ring_mekf"/>
  </component>
  <component name="ring_mekf_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/campaign_estimate/ring_mekf"/>
    <input port="reference" topic="hand/truth/ring_lower"/>
    <output port="total" topic="hand/campaign_error/ring_mekf"/>
  </component>
  <!-- No check (Test Row 1). -->
  <component name="ring_mekf_unchecked" type="orientation/FingerMekf">
    <param name="min_calibration" value="0"/>
    <param name="max_field_norm_deviation" value="inf"/>
    <param name="max_field_dip_deviation_rad" value="inf"/>
    <param name="max_gyr_jump_rad_s" value="inf"/>
    <param name="max_rate_for_acc_rad_s" value="inf"/>
    <param name="max_acc_norm_deviation_m_s2" value="inf"/>
    <param name="max_neighbour_acc_norm_difference_m_s2" value="inf"/>
    <input port="imu_palm" topic="hand/bno/palm"/>
    <input port="imu_lower" topic="hand/bno/ring_lower"/>
    <input port="imu_upper" topic="hand/bno/ring_upper"/>
    <output port="estimate_palm" topic="hand/campaign_estimate/ring_mekf_unchecked_palm"/>
    <output port="estimate_lower" topic="hand/campaign_estimate/ring_mekf_unchecked"/>
  </component>
  <component name="ring_mekf_unchecked_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/campaign_estimate/ring_mekf_unchecked"/>
    <input port="reference" topic="hand/truth/ring_lower"/>
    <output port="total" topic="hand/campaign_error/ring_mekf_unchecked"/>
  </component>
  <!-- Criterion (1) at FingerMekf's default, a status of at least 2, on every check. -->
  <component name="ring_mekf_calib2" type="orientation/FingerMekf">
    <param name="min_calibration" value="2"/>
    <input port="imu_palm" topic="hand/bno/palm"/>
    <input port="imu_lower" topic="hand/bno/ring_lower"/>
    <input port="imu_upper" topic="hand/bno/ring_upper"/>
    <output port="estimate_lower" topic="hand/campaign_estimate/ring_mekf_calib2"/>
  </component>
  <component name="ring_mekf_calib2_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/campaign_estimate/ring_mekf_calib2"/>
    <input port="reference" topic="hand/truth/ring_lower"/>
    <output port="total" topic="hand/campaign_error/ring_mekf_calib2"/>
  </component>
  <!-- Criterion (2), the field's norm and dip, off. -->
  <component name="ring_mekf_no2" type="orientation/FingerMekf">
    <param name="min_calibration" value="0"/>
    <param name="max_field_norm_deviation" value="inf"/>
    <param name="max_field_dip_deviation_rad" value="inf"/>
    <input port="imu_palm" topic="hand/bno/palm"/>
    <input port="imu_lower" topic="hand/bno/ring_lower"/>
    <input port="imu_upper" topic="hand/bno/ring_upper"/>
    <output port="estimate_lower" topic="hand/campaign_estimate/ring_mekf_no2"/>
  </component>
  <component name="ring_mekf_no2_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/campaign_estimate/ring_mekf_no2"/>
    <input port="reference" topic="hand/truth/ring_lower"/>
    <output port="total" topic="hand/campaign_error/ring_mekf_no2"/>
  </component>
  <!-- Criterion (3), gyroscope spikes, off. -->
  <component name="ring_mekf_no3" type="orientation/FingerMekf">
    <param name="min_calibration" value="0"/>
    <param name="max_gyr_jump_rad_s" value="inf"/>
    <input port="imu_palm" topic="hand/bno/palm"/>
    <input port="imu_lower" topic="hand/bno/ring_lower"/>
    <input port="imu_upper" topic="hand/bno/ring_upper"/>
    <output port="estimate_lower" topic="hand/campaign_estimate/ring_mekf_no3"/>
  </component>
  <component name="ring_mekf_no3_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/campaign_estimate/ring_mekf_no3"/>
    <input port="reference" topic="hand/truth/ring_lower"/>
    <output port="total" topic="hand/campaign_error/ring_mekf_no3"/>
  </component>
  <!-- Criterion (4), linear acceleration by the rate and the norm, off. -->
  <component name="ring_mekf_no4" type="orientation/FingerMekf">
    <param name="min_calibration" value="0"/>
    <param name="max_rate_for_acc_rad_s" value="inf"/>
    <param name="max_acc_norm_deviation_m_s2" value="inf"/>
    <input port="imu_palm" topic="hand/bno/palm"/>
    <input port="imu_lower" topic="hand/bno/ring_lower"/>
    <input port="imu_upper" topic="hand/bno/ring_upper"/>
    <output port="estimate_lower" topic="hand/campaign_estimate/ring_mekf_no4"/>
  </component>
  <component name="ring_mekf_no4_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/campaign_estimate/ring_mekf_no4"/>
    <input port="reference" topic="hand/truth/ring_lower"/>
    <output port="total" topic="hand/campaign_error/ring_mekf_no4"/>
  </component>
  <!-- Criterion (5), the neighbouring phalanx's norm, off. -->
  <component name="ring_mekf_no5" type="orientation/FingerMekf">
    <param name="min_calibration" value="0"/>
    <param name="max_neighbour_acc_norm_difference_m_s2" value="inf"/>
    <input port="imu_palm" topic="hand/bno/palm"/>
    <input port="imu_lower" topic="hand/bno/ring_lower"/>
    <input port="imu_upper" topic="hand/bno/ring_upper"/>
    <output port="estimate_lower" topic="hand/campaign_estimate/ring_mekf_no5"/>
  </component>
  <component name="ring_mekf_no5_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/campaign_estimate/ring_mekf_no5"/>
    <input port="reference" topic="hand/truth/ring_lower"/>
    <output port="total" topic="hand/campaign_error/ring_mekf_no5"/>
  </component>
  <component name="bno_error" type="orientation/OrientationError">
    <input port="estimate" topic="hand/bno_fusion/ring_lower"/>
    <input port="reference" topic="hand/truth/ring_lower"/>
    <output port="total" topic="hand/campaign_error/bno"/>
  </component>
  <!-- The paper's measure is the rotation of r_1 relative to the palm: the lower ring joint's
       angle (orientation/JointAngle, twist about the palm's y; the palm's board is turned 90 deg
       about the palm's z, as estimation.xml's joint angles say) from the true, the two MEKF's and
       the fusion's palm and r_1 orientations. -->
  <component name="truth_joint" type="orientation/JointAngle">
    <param name="axis" value="[0, 1, 0]"/>
    <param name="parent_mounting" value="[0.7071067811865476, 0, 0, -0.7071067811865476]"/>
    <input port="parent" topic="hand/truth/palm"/>
    <input port="child" topic="hand/truth/ring_lower"/>
    <output port="angle" topic="hand/campaign_joint/truth"/>
  </component>
  <component name="ring_mekf_joint" type="orientation/JointAngle">
    <param name="axis" value="[0, 1, 0]"/>
    <param name="parent_mounting" value="[0.7071067811865476, 0, 0, -0.7071067811865476]"/>
    <input port="parent" topic="hand/campaign_estimate/ring_mekf_palm"/>
    <input port="child" topic="hand/campaign_estimate/ring_mekf"/>
    <output port="angle" topic="hand/campaign_joint/ring_mekf"/>
  </component>
  <component name="ring_mekf_unchecked_joint" type="orientation/JointAngle">
    <param name="axis" value="[0, 1, 0]"/>
    <param name="parent_mounting" value="[0.7071067811865476, 0, 0, -0.7071067811865476]"/>
    <input port="parent" topic="hand/campaign_estimate/ring_mekf_unchecked_palm"/>
    <input port="child" topic="hand/campaign_estimate/ring_mekf_unchecked"/>
    <output port="angle" topic="hand/campaign_joint/ring_mekf_unchecked"/>
  </component>
  <component name="bno_joint" type="orientation/JointAngle">
    <param name="axis" value="[0, 1, 0]"/>
    <param name="parent_mounting" value="[0.7071067811865476, 0, 0, -0.7071067811865476]"/>
    <input port="parent" topic="hand/bno_fusion/palm"/>
    <input port="child" topic="hand/bno_fusion/ring_lower"/>
    <output port="angle" topic="hand/campaign_joint/bno"/>
  </component>
  <component name="zero" type="std/SignalSource" rate="1">
    <param name="amplitude" value="0"/>
    <output port="y" topic="zero"/>
  </component>
  <!-- The errors for the figures (Fig. 3); the campaign removes it from the repetitions it does
       not plot. -->
  <component name="recorder" type="std/CsvRecorder" rate="10">
    <input port="in" topic="hand/true_joint_angles"/>
    <input port="in" topic="hand/campaign_joint/truth"/>
    <input port="in" topic="hand/campaign_error/ring_mekf"/>
    <input port="in" topic="hand/campaign_error/ring_mekf_unchecked"/>
    <input port="in" topic="hand/campaign_error/bno"/>
  </component>
</graph>
