<!-- The soft neck on the robot: the inclination loop of inclination_loop.xml (eq. 18's FOPI at
     Ts = 0.025 s on the IMU's inclination, orientation in open loop, the interlock) and the motor
     level of motor_loops.xml
     (eq. 5 per motor, csv) on the real bus socketcan:can0, the three iPOS4808 drives at node ids
     1-3, and the tip's MPU-9250 on its Arduino over USB (neck/ImuLink, binary streaming mode:
     raw 9-axis samples at 200 Hz) -> orientation/Mahony (9-axis) -> neck/TiltSensor (offsets
     over the first 500 estimates, eqs. 6-9; inclination and orientation, eqs. 10-15).
     plexus check configs/neck/hardware.xml checks it without hardware (ctest
     check/configs/neck/hardware.xml).

     Before the first run:
     1. The CAN side: everything configs/canopen/neck_hardware.xml's comment says (wiring and
        termination, can0's bitrate and restart-ms, the boot-ups seen with plexus can dump, the
        drives' setup in EasyMotion Studio: encoder lines 500, gear 3.7, slow loop 1 ms, CSV
        (mode 9) in the firmware, the quick-stop deceleration 0x6085, the reaction to lost
        communication). Run that graph first: it moves nothing until enabled and then holds.
     2. The IMU: flash plugins/neck/imu_link/firmware/neck_imu (plugins/neck/imu_link/README.md,
        "Setting up the board"; SERIAL_BAUD 115200), put the user in the dialout group, and find
        the board's link with ls /dev/serial/by-id/ (the name carries the board's serial
        number): plexus run configs/neck/hardware.xml --set imu.device=/dev/serial/by-id/...
        (or edit the default below). Then check the stream alone, before the motors:
          plexus topic echo neck/imu_health    (connected, frames_ok growing, stale false)
        while this graph runs with the drives not enabled.
     3. The mounting: neck/TiltSensor's orientation is measured from cable 1 counter-clockwise
        seen from above; sensor_x_azimuth_deg is the azimuth of the MPU-9250's x axis (0 here:
        measure yours, tilt the neck towards cable 1 by hand, neck/orientation must read about 0).
     4. The directions: neck/InverseKinematics takes a positive motor angle (output shaft) to
        shorten its cable, theta_i = (0.1 m - L_i) 180 / (pi 0.01 m) (plugins/neck/kinematics/
        README.md). Check it with a small inclination target towards cable 1 (orientation 0,
        below): motor 1 must wind its cable in. A motor that winds the wrong way bends the neck
        away from the target, and the loop on the IMU then pushes further (reverse it in the
        drive's setup, not here).

     Running it: plexus run configs/neck/hardware.xml --output-dir out/neck_hw
     Keep the neck straight and still for the first ~10 s: opening the serial port resets the
     board, which calibrates for about 5 s before its banner; then neck/TiltSensor averages 500
     estimates (2.5 s) into the offsets (neck/imu_calibrated turns true). The drives are
     verified, configured and left in Switched on: nothing moves until an operator enables them
     with a rising edge of neck/enable (false first if it was true before):
          plexus topic pub neck/enable plexus::msg::Flag '{value: true}' -1
     The targets are 0 (straight) here, so enabled, the motors hold the angles they powered up at
     (an incremental encoder's 0). Raise the inclination target a few degrees at a time while
     running, e.g.
          plexus param set plexus/neck_hardware/inclination_target.amplitude 5
          plexus param set plexus/neck_hardware/orientation_target.amplitude 90
     (the loop closes on the IMU; the workspace, 40 deg, bounds the command). Do not set a target
     while the drives are not enabled: the FOPIs would wind up against motors that do not move.
     Stopping: a quick stop of all three drives, holding the neck where it is, comes from any
     drive fault (lost heartbeat, EMCY, bus-off) or the IMU's inclination silent for 0.1 s
     (after 15 s of grace for the board's reset and the calibration): the interlock (std/Watchdog)
     latches neck/quick_stop. To stop by hand: plexus topic pub neck/enable plexus::msg::Flag
     '{value: false}' -1 (back to Switched on: the motors lose their torque and the spring pulls
     the neck back towards straight, payload and all), then Ctrl-C. After a trip: find its cause (the log names the topic), then a rising
     edge of neck/fault_reset clears the interlock (refused while the IMU is silent) and the
     drives' faults; the drives then need a new enable. -->
<graph name="neck_hardware">
  <include file="motor_loops.xml">
    <!-- Add ?record=FILE to the master's bus to keep every frame as a candump log (docs/can.md). -->
    <set param="master.bus" value="socketcan:can0"/>
    <set param="master.restart_after_ms" value="0"/>
    <set param="drive1.bus" value="socketcan:can0"/>
    <set param="drive2.bus" value="socketcan:can0"/>
    <set param="drive3.bus" value="socketcan:can0"/>
    <set param="drive1.auto_enable" value="false"/>
    <set param="drive2.auto_enable" value="false"/>
    <set param="drive3.auto_enable" value="false"/>
  </include>
  <!-- Straight (targets 0) until an operator sets a target; the board's reset and calibration
       (about 6 s, 10 s if it did not reset: ImuLink's banner_timeout) and the TiltSensor's 2.5 s
       come before the first inclination. -->
  <include file="inclination_loop.xml">
    <set param="inclination_target.amplitude" value="0"/>
    <set param="inclination_target.start_time" value="0"/>
    <set param="interlock.startup_grace" value="15"/>
  </include>

  <!-- The Arduino Mega 2560 of the paper's lab (USB 2341:0042); 0000 stands for its serial
       number: ls /dev/serial/by-id/. -->
  <component name="imu" type="neck/ImuLink" rate="200">
    <param name="device" value="/dev/serial/by-id/usb-Arduino__www.arduino.cc__0042_0000-if00"/>
    <param name="baud" value="115200"/>
    <param name="mode" value="binary"/>
    <output port="imu" topic="neck/imu"/>
    <output port="health" topic="neck/imu_health"/>
  </component>
  <component name="attitude" type="orientation/Mahony">
    <input port="imu" topic="neck/imu"/>
    <output port="estimate" topic="neck/attitude"/>
  </component>
  <component name="tilt" type="neck/TiltSensor">
    <param name="sensor_x_azimuth_deg" value="0"/>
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

  <component name="recorder" type="std/CsvRecorder" rate="100">
    <input port="in" topic="neck/inclination_target"/>
    <input port="in" topic="neck/inclination_command"/>
    <input port="in" topic="neck/inclination"/>
    <input port="in" topic="neck/orientation"/>
    <input port="in" topic="neck/kinematic_inclination"/>
    <input port="in" topic="neck/kinematic_orientation"/>
    <input port="in" topic="neck/quick_stop"/>
    <input port="in" topic="neck/imu_health"/>
    <input port="in" topic="motor1/position_deg"/>
    <input port="in" topic="motor2/position_deg"/>
    <input port="in" topic="motor3/position_deg"/>
  </component>
</graph>
