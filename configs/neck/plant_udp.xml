<!-- The simulated neck as a process of its own, the plant of closed_loop_udp.xml: simulated_neck.xml
     (three simulated iPOS drives, neck/SimulatedNeck with plant.payload grams, orientation/Mahony
     and neck/TiltSensor on its IMU) with its drives behind a cannelloni UDP tunnel instead of
     virtual:neck, as a Raspberry Pi in front of the neck's can0 would put them. This end listens
     on UDP 20000 and sends to 20001, the controller's end the opposite. The three simulators
     share one endpoint of the tunnel (canopen/SimulatedIposDrive: a UDP port is bound once).
     neck/inclination (and neck/orientation, plant/true_*) go to the controller over DDS; the
     topic's liveliness lease is the controller's, so both files declare it alike: a killed plant
     is a lost writer there within 250 ms. The encoders' forward kinematics here reads the
     controller's drives over DDS (neck/kinematic_*).
     On the wall clock only (the other process does not follow a lockstep clock). Start it first,
     or within the controller's drives' boot_timeout_ms (2 s):
       plexus run configs/neck/plant_udp.xml --domain 7
       plexus run configs/neck/closed_loop_udp.xml --domain 7 --duration 30 --output-dir out/neck
     tests/cli/neck_udp_test.cpp runs both, on free ports and a domain of their own. -->
<graph name="neck_plant_udp">
  <topic name="neck/inclination" liveliness_ms="250"/>
  <include file="simulated_neck.xml">
    <set param="sim1.bus" value="cannelloni:udp://127.0.0.1:20001?local=20000"/>
    <set param="sim2.bus" value="cannelloni:udp://127.0.0.1:20001?local=20000"/>
    <set param="sim3.bus" value="cannelloni:udp://127.0.0.1:20001?local=20000"/>
  </include>
</graph>
