<!-- closed_loop.xml with the neck in another process (plant_udp.xml) or behind a Raspberry Pi:
     the motor level (motor_loops.xml) on the controller's end of a cannelloni UDP tunnel
     (listening on 20001, sending to 20000) and the inclination loop (inclination_loop.xml: 15 deg
     at orientation 0 from 4 s, the interlock) on the IMU's inclination, which comes over DDS.
     The drives name the bus without its ?options (plugins/canopen: the master's are its own).
     On the wall clock only; start the plant first (plant_udp.xml's comment has the commands).
     When the plant's process dies: its drives' heartbeats stop (each drive faults: heartbeat
     loss) and neck/inclination stops coming; the interlock trips on the first of these (the IMU
     silent for 0.1 s) and latches neck/quick_stop (a drive with no bus cannot obey it: on a real
     neck the drives' own reaction to lost communication then holds). Within the topic's 250 ms
     liveliness lease the host also sees its writer lost and holds inclination_loop (its
     measurement is required): not stepped, its command's safe value 0 written once, until a
     sample comes. The interlock stays tripped until a reset finds the inclination fresh again.
     tests/cli/neck_udp_test.cpp runs both, on free ports and a domain of their own. -->
<graph name="neck_closed_loop_udp">
  <topic name="neck/inclination" liveliness_ms="250"/>
  <include file="motor_loops.xml">
    <set param="master.bus" value="cannelloni:udp://127.0.0.1:20000?local=20001"/>
    <set param="drive1.bus" value="cannelloni:udp://127.0.0.1:20000"/>
    <set param="drive2.bus" value="cannelloni:udp://127.0.0.1:20000"/>
    <set param="drive3.bus" value="cannelloni:udp://127.0.0.1:20000"/>
  </include>
  <include file="inclination_loop.xml"/>

  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="neck/inclination_target"/>
    <input port="in" topic="neck/inclination_command"/>
    <input port="in" topic="neck/inclination"/>
    <input port="in" topic="neck/quick_stop"/>
    <input port="in" topic="motor1/position_deg"/>
  </component>
</graph>
