<!-- A recording of the hand's eleven IMU topics (hand/imu/<sensor>, plexus::msg::ImuSample) run
     through the estimators (estimators.xml) on the wall clock: the samples come over DDS from
     plexus play (docs/tools.md, "play"), header stamps and all, and the filters time their
     updates by those stamps, so a replay gives the estimates of the run it recorded. The joint
     angles go to hand/joint_angles and to replay/hand_joint_angles.csv in the run's output
     directory. A recording is made with plexus record 'hand/imu/*' while the hand runs (the real
     one: hardware.xml; a simulated one: recording.xml).
     The IMU topics keep 256 samples each, reliable (2.5 s at 100 Hz), so that samples that come
     before the executor runs or faster than the estimators step wait for them instead of
     replacing each other; the joint angles 16, for the recorder's sake.
     Run (two shells, one domain), and play once the graph runs (its first plexus/diagnostics
     sample; samples queued before it come to the filters in one burst, more than the four per
     sensor their stamp pairing keeps):
       plexus run configs/hand/replay.xml --domain 7 --duration 10 --output-dir out/replay
       plexus topic echo plexus/diagnostics --once --domain 7 > /dev/null
       plexus play hand.mcap --topics 'hand/imu/*' --wait-readers 1 --domain 7
     Tested by replay_test.sh (ctest replay/configs/hand/replay.xml). -->
<graph name="hand_replay">
  <topic name="hand/imu/palm" reliability="reliable" depth="256"/>
  <topic name="hand/imu/thumb_base" reliability="reliable" depth="256"/>
  <topic name="hand/imu/thumb_lower" reliability="reliable" depth="256"/>
  <topic name="hand/imu/index_lower" reliability="reliable" depth="256"/>
  <topic name="hand/imu/index_upper" reliability="reliable" depth="256"/>
  <topic name="hand/imu/middle_lower" reliability="reliable" depth="256"/>
  <topic name="hand/imu/middle_upper" reliability="reliable" depth="256"/>
  <topic name="hand/imu/ring_lower" reliability="reliable" depth="256"/>
  <topic name="hand/imu/ring_upper" reliability="reliable" depth="256"/>
  <topic name="hand/imu/little_lower" reliability="reliable" depth="256"/>
  <topic name="hand/imu/little_upper" reliability="reliable" depth="256"/>
  <topic name="hand/joint_angles" depth="16"/>
  <include file="estimators.xml"/>
  <component name="recorder" type="std/CsvRecorder" rate="100">
    <param name="directory" value="replay"/>
    <input port="in" topic="hand/joint_angles"/>
  </component>
</graph>
