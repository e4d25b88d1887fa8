<!-- The hub-to-valve latency of one control cycle (bench/hand_latency.sh, docs/performance.md,
     "The pneumatic hand"): configs/hand/hardware.xml as a user with the hand runs it (hub, the five
     filters, joint angles, the interlock, the controller, the valve terminal, the recorder), its
     hub on loopback UDP from hand_hub_sim and its terminal hand_valve_sim on loopback, with the
     references of references.xml so that every DOF is controlled. hand_hub_sim bends the upper
     ring phalanx's sensor between 0.6 and 0.8 rad (--stimulus 8 --stimulus-low 0.6), and the
     upper ring phalanx's reference is the middle of that, 0.7 rad, so that its channel stays off
     its pressure limits and each move shows in its setpoint. The script sets the ports.
     Two settings differ from hardware.xml, each because of the simulated hub, not of the path
     measured: (1) the hub reads its eleven sensors one after another, 0.8 ms each, and stamps
     each with its own read time, so a frame's stamps span 8.8 ms, more than the filters' and the
     joint angles' default max_stamp_skew_s of 5 ms: the ring and little phalanges would miss
     their instants and the controller fault on their NaN angles (found here; reported). 9 ms
     pairs a frame's eleven and not the next frame's, which comes 10 ms later. (2) hand_hub_sim's
     chips report CALIB_STAT 0 on the wall clock, which criterion (1)'s min_calibration 2 refuses:
     every measurement would be dropped and the estimates frozen; 0 lets them through. -->
<graph name="hand_latency">
  <include file="../../configs/hand/hardware.xml">
    <set param="hub.link" value="udp:127.0.0.1:17781"/>
    <set param="valves.address" value="127.0.0.1"/>
    <set param="valves.port" value="17777"/>
    <set param="valves.local_port" value="17776"/>
    <set param="thumb_mekf.max_stamp_skew_s" value="0.009"/>
    <set param="thumb_mekf.min_calibration" value="0"/>
    <set param="index_mekf.max_stamp_skew_s" value="0.009"/>
    <set param="index_mekf.min_calibration" value="0"/>
    <set param="middle_mekf.max_stamp_skew_s" value="0.009"/>
    <set param="middle_mekf.min_calibration" value="0"/>
    <set param="ring_mekf.max_stamp_skew_s" value="0.009"/>
    <set param="ring_mekf.min_calibration" value="0"/>
    <set param="little_mekf.max_stamp_skew_s" value="0.009"/>
    <set param="little_mekf.min_calibration" value="0"/>
    <set param="joint_angles.max_stamp_skew_s" value="0.009"/>
  </include>
  <!-- The stimulated sensor's samples as the host's hub component wrote them, with their graph
       times (CLOCK_MONOTONIC plus a constant): where the frame was picked up. The setpoints'
       times are in hardware.xml's recording/hand_setpoints.csv. -->
  <component name="stimulus_recorder" type="std/CsvRecorder" rate="100">
    <param name="directory" value="recording"/>
    <input port="in" topic="hand/imu/ring_upper"/>
  </component>
  <include file="../../configs/hand/references.xml">
    <set param="ring_upper_reference.offset" value="0.7"/>
  </include>
</graph>
