<!-- The simulated soft neck, included by the neck's simulated graphs: three Technosoft iPOS4808
     drives (canopen/SimulatedIposDrive, nodes 1-3, eq. 4's motor model) on virtual:neck, whose
     true output-shaft angles wind the cables of neck/SimulatedNeck (elastic cables, the A228
     spring of Table 1, the payload's weight, coil friction; plugins/neck/simulated_neck/README.md),
     its MPU-9250 at the tip read by orientation/Mahony (the correct 9-axis filter) and
     neck/TiltSensor (offsets over the first 500 estimates with the neck straight, eqs. 6-9; the
     inclination and orientation of eqs. 10-15 in their exact form) into neck/inclination and
     neck/orientation; and neck/ForwardKinematics from the drives' encoders, what the kinematic
     model says the neck does (the paper's Figs. 11-12, 21-22).
     The payload is plant.payload (g, 0-1000, 500 by default; changeable at run time). -->
<graph name="neck_simulated_neck">
  <component name="sim1" type="canopen/SimulatedIposDrive" rate="1000">
    <param name="bus" value="virtual:neck"/>
    <param name="node" value="1"/>
    <output port="position" topic="sim1/true_position_deg"/>
    <output port="velocity" topic="sim1/true_velocity_rpm"/>
  </component>
  <component name="sim2" type="canopen/SimulatedIposDrive" rate="1000">
    <param name="bus" value="virtual:neck"/>
    <param name="node" value="2"/>
    <output port="position" topic="sim2/true_position_deg"/>
    <output port="velocity" topic="sim2/true_velocity_rpm"/>
  </component>
  <component name="sim3" type="canopen/SimulatedIposDrive" rate="1000">
    <param name="bus" value="virtual:neck"/>
    <param name="node" value="3"/>
    <output port="position" topic="sim3/true_position_deg"/>
    <output port="velocity" topic="sim3/true_velocity_rpm"/>
  </component>
  <component name="plant" type="neck/SimulatedNeck" rate="1000">
    <input port="motor1" topic="sim1/true_position_deg"/>
    <input port="motor2" topic="sim2/true_position_deg"/>
    <input port="motor3" topic="sim3/true_position_deg"/>
    <output port="inclination" topic="plant/true_inclination_deg"/>
    <output port="orientation" topic="plant/true_orientation_deg"/>
    <output port="imu" topic="neck/imu"/>
  </component>
  <component name="attitude" type="orientation/Mahony">
    <input port="imu" topic="neck/imu"/>
    <output port="estimate" topic="neck/attitude"/>
  </component>
  <component name="tilt" type="neck/TiltSensor">
    <input port="estimate" topic="neck/attitude"/>
    <output port="inclination" topic="neck/inclination"/>
    <output port="orientation" topic="neck/orientation"/>
    <output port="calibrated" topic="neck/imu_calibrated"/>
  </component>
  <component name="encoder_kinematics" type="neck/ForwardKinematics" rate="100">
    <input port="motor1" topic="motor1/position_deg"/>
    <input port="motor2" topic="motor2/position_deg"/>
    <input port="motor3" topic="motor3/position_deg"/>
    <output port="inclination" topic="neck/kinematic_inclination"/>
    <output port="orientation" topic="neck/kinematic_orientation"/>
  </component>
</graph>
