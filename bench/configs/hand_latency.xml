<!-- The hub-to-valve latency of one control cycle (bench/hand_latency.sh, docs/performance.md,
     "The pneumatic hand"): configs/hand/hardware.xml as a user with the hand runs it (hub, the five
     filters, joint angles, the interlock, the controller, the valve terminal, the recorder), its
     hub on loopback UDP from hand_hub_sim and its terminal hand_valve_sim on loopback, with the
     references of references.xml so that every DOF is controlled. hand_hub_sim bends the upper
     ring phalanx's sensor between 0.6 and 0.8 rad (--stimulus 8 --stimulus-low 0.6), and the
     upper ring phalanx's reference is the middle of that, 0.7 rad, so that its channel stays off
     its pressure limits and each move shows in its setpoint. The script sets the ports.
     Nothing else differs from hardware.xml: its estimators pair a hub frame's eleven stamps by
     frame (frame_span_s) and its hub reports chips on restored profiles calibrated; the
     script seeds the calibration folder with hand_hub_sim's profiles. -->
<graph name="hand_latency">
  <include file="../../configs/hand/hardware.xml">
    <set param="hub.link" value="udp:127.0.0.1:17781"/>
    <set param="valves.address" value="127.0.0.1"/>
    <set param="valves.port" value="17777"/>
    <set param="valves.local_port" value="17776"/>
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
