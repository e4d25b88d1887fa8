<!-- The hand's estimation (included by estimation.xml, closed_loop.xml, hardware.xml and
     replay.xml): one orientation/FingerMekf per finger on hand/imu/<sensor> (the thumb's on the
     palm, its base and its lower phalanx; plugins/orientation/README.md, "FingerMekf": criterion
     (5) and the gyroscope rule across the phalanges, the palm run in one) and hand/JointAngles on
     their eleven estimates, on hand/joint_angles (rad, layout order, NaN for thumb_upper). The
     index finger's filter gives the palm's estimate; the other four would run the same palm
     block on the same samples, so they do not (run_palm false: their phalanges' estimates are
     the same bit for bit). Per sensor the estimate on
     hand/estimate/<sensor> and its diagnostics (criteria 1-4) on hand/diagnostics/<sensor>, per
     finger criterion (5)'s and the gyroscope rule's decisions on hand/checks/<finger>.
     The joint angles' mounting: the palm's board is turned 90 deg about the palm's z, and the
     thumb's base 60 deg about it before its swivel (plugins/hand/simulated_hand/README.md,
     "Geometry"); a real hand's are measured and set here (joint_angles.mounting_*,
     zero_angles_rad). -->
<graph name="hand_estimators">
  <component name="thumb_mekf" type="orientation/FingerMekf">
    <param name="run_palm" value="false"/>
    <input port="imu_palm" topic="hand/imu/palm"/>
    <input port="imu_lower" topic="hand/imu/thumb_base"/>
    <input port="imu_upper" topic="hand/imu/thumb_lower"/>
    <output port="estimate_lower" topic="hand/estimate/thumb_base"/>
    <output port="estimate_upper" topic="hand/estimate/thumb_lower"/>
    <output port="diagnostics_lower" topic="hand/diagnostics/thumb_base"/>
    <output port="diagnostics_upper" topic="hand/diagnostics/thumb_lower"/>
    <output port="checks" topic="hand/checks/thumb"/>
  </component>
  <component name="index_mekf" type="orientation/FingerMekf">
    <input port="imu_palm" topic="hand/imu/palm"/>
    <input port="imu_lower" topic="hand/imu/index_lower"/>
    <input port="imu_upper" topic="hand/imu/index_upper"/>
    <output port="estimate_palm" topic="hand/estimate/palm"/>
    <output port="diagnostics_palm" topic="hand/diagnostics/palm"/>
    <output port="estimate_lower" topic="hand/estimate/index_lower"/>
    <output port="estimate_upper" topic="hand/estimate/index_upper"/>
    <output port="diagnostics_lower" topic="hand/diagnostics/index_lower"/>
    <output port="diagnostics_upper" topic="hand/diagnostics/index_upper"/>
    <output port="checks" topic="hand/checks/index"/>
  </component>
  <component name="middle_mekf" type="orientation/FingerMekf">
    <param name="run_palm" value="false"/>
    <input port="imu_palm" topic="hand/imu/palm"/>
    <input port="imu_lower" topic="hand/imu/middle_lower"/>
    <input port="imu_upper" topic="hand/imu/middle_upper"/>
    <output port="estimate_lower" topic="hand/estimate/middle_lower"/>
    <output port="estimate_upper" topic="hand/estimate/middle_upper"/>
    <output port="diagnostics_lower" topic="hand/diagnostics/middle_lower"/>
    <output port="diagnostics_upper" topic="hand/diagnostics/middle_upper"/>
    <output port="checks" topic="hand/checks/middle"/>
  </component>
  <component name="ring_mekf" type="orientation/FingerMekf">
    <param name="run_palm" value="false"/>
    <input port="imu_palm" topic="hand/imu/palm"/>
    <input port="imu_lower" topic="hand/imu/ring_lower"/>
    <input port="imu_upper" topic="hand/imu/ring_upper"/>
    <output port="estimate_lower" topic="hand/estimate/ring_lower"/>
    <output port="estimate_upper" topic="hand/estimate/ring_upper"/>
    <output port="diagnostics_lower" topic="hand/diagnostics/ring_lower"/>
    <output port="diagnostics_upper" topic="hand/diagnostics/ring_upper"/>
    <output port="checks" topic="hand/checks/ring"/>
  </component>
  <component name="little_mekf" type="orientation/FingerMekf">
    <param name="run_palm" value="false"/>
    <input port="imu_palm" topic="hand/imu/palm"/>
    <input port="imu_lower" topic="hand/imu/little_lower"/>
    <input port="imu_upper" topic="hand/imu/little_upper"/>
    <output port="estimate_lower" topic="hand/estimate/little_lower"/>
    <output port="estimate_upper" topic="hand/estimate/little_upper"/>
    <output port="diagnostics_lower" topic="hand/diagnostics/little_lower"/>
    <output port="diagnostics_upper" topic="hand/diagnostics/little_upper"/>
    <output port="checks" topic="hand/checks/little"/>
  </component>
  <component name="joint_angles" type="hand/JointAngles">
    <param name="mounting_palm" value="[0.7071067811865476, 0, 0, -0.7071067811865476]"/>
    <param name="zero_angles_rad" value="[1.0471975511965976, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]"/>
    <input port="estimate_palm" topic="hand/estimate/palm"/>
    <input port="estimate_thumb_base" topic="hand/estimate/thumb_base"/>
    <input port="estimate_thumb_lower" topic="hand/estimate/thumb_lower"/>
    <input port="estimate_index_lower" topic="hand/estimate/index_lower"/>
    <input port="estimate_index_upper" topic="hand/estimate/index_upper"/>
    <input port="estimate_middle_lower" topic="hand/estimate/middle_lower"/>
    <input port="estimate_middle_upper" topic="hand/estimate/middle_upper"/>
    <input port="estimate_ring_lower" topic="hand/estimate/ring_lower"/>
    <input port="estimate_ring_upper" topic="hand/estimate/ring_upper"/>
    <input port="estimate_little_lower" topic="hand/estimate/little_lower"/>
    <input port="estimate_little_upper" topic="hand/estimate/little_upper"/>
    <output port="joint_angles" topic="hand/joint_angles"/>
  </component>
</graph>
