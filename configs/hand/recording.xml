<!-- A short simulated run to replay (replay.xml; the replay test, replay_test.sh): the simulated
     hand in open loop (simulated_hand.xml: the upper middle phalanx's 0.5 bar step at 0.5 s), the
     estimators (estimators.xml), and the joint angles they give in recording/hand_joint_angles.csv
     of the run's output directory, to compare with the replay's. Record its IMU topics over DDS
     while it runs paced at real time (the IMU topics keep 16 samples, so that a recorder that
     falls behind for a moment loses none; replay_test.sh keeps the IMUs silent for the first
     1.5 s, hand.silent_sensor, so that the recorder has found every topic before the first
     sample, and the estimators of both runs start on the same one):
       plexus record 'hand/imu/*' -o hand.mcap --domain 7 &
       plexus run configs/hand/recording.xml --sim --rate 1 --duration 4 --domain 7 -->
<graph name="hand_recording">
  <topic name="hand/imu/palm" reliability="reliable" depth="16"/>
  <topic name="hand/imu/thumb_base" reliability="reliable" depth="16"/>
  <topic name="hand/imu/thumb_lower" reliability="reliable" depth="16"/>
  <topic name="hand/imu/index_lower" reliability="reliable" depth="16"/>
  <topic name="hand/imu/index_upper" reliability="reliable" depth="16"/>
  <topic name="hand/imu/middle_lower" reliability="reliable" depth="16"/>
  <topic name="hand/imu/middle_upper" reliability="reliable" depth="16"/>
  <topic name="hand/imu/ring_lower" reliability="reliable" depth="16"/>
  <topic name="hand/imu/ring_upper" reliability="reliable" depth="16"/>
  <topic name="hand/imu/little_lower" reliability="reliable" depth="16"/>
  <topic name="hand/imu/little_upper" reliability="reliable" depth="16"/>
  <include file="simulated_hand.xml"/>
  <include file="estimators.xml"/>
  <component name="recorder" type="std/CsvRecorder" rate="100">
    <param name="directory" value="recording"/>
    <input port="in" topic="hand/joint_angles"/>
  </component>
</graph>
