<!-- The soft neck with its inclination loop closed on the IMU (the paper's section 7, Fig. 15):
     inclination_loop.xml (eq. 18's FOPI at Ts = 0.025 s on the IMU's inclination, the orientation
     in open loop; 15 deg at orientation 0 from 4 s; the interlock) over the motor level
     (motor_loops.xml), on the simulated neck (simulated_neck.xml) with plant.payload grams at the
     tip.
     Run: plexus run configs/neck/closed_loop.xml --sim --duration 12 --output-dir out/neck
          plexus run configs/neck/closed_loop.xml --sim --duration 12 --set plant.payload=1000
     Tested by closed_loop.test.xml and imu_silent.test.xml. -->
<graph name="neck_closed_loop">
  <include file="motor_loops.xml"/>
  <include file="simulated_neck.xml"/>
  <include file="inclination_loop.xml"/>

  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="neck/inclination_target"/>
    <input port="in" topic="neck/inclination_command"/>
    <input port="in" topic="neck/inclination"/>
    <input port="in" topic="neck/orientation"/>
    <input port="in" topic="neck/kinematic_inclination"/>
    <input port="in" topic="neck/kinematic_orientation"/>
    <input port="in" topic="plant/true_inclination_deg"/>
  </component>
</graph>
