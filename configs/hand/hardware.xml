<!-- The hand on the robot: the eleven BNO055 behind the sensor hub (hand/SensorHub, HHP v1,
     plugins/hand/sensor_hub/README.md) on its serial port, the estimation of estimators.xml on
     their raw samples (hand/imu/<sensor>), hand/TrackingControl (tracking_controller.xml) on
     that estimate, the interlock (safety.xml), and the valve terminal (hand/ValveTerminal, PTP v1
     over UDP, plugins/hand/valve_terminal/README.md) taking the controller's setpoints.
     plexus check configs/hand/hardware.xml checks it without hardware (ctest
     check/configs/hand/hardware.xml).

     Before the first run:
     1. The hub: flash plugins/hand/sensor_hub/firmware/hand_hub (its README), wire the eleven
        sensors as it says, put the user in the dialout group and find the board with
        ls /dev/serial/by-id/; then: --set hub.link=serial:/dev/serial/by-id/...?baud=2000000
        (or udp:0.0.0.0:7781?hub=ADDRESS:PORT for a hub on the network).
     2. The terminal: its address and ports (Festo's defaults 192.168.4.34, 7777 and 7776 here):
        --set valves.address=... --set valves.port=... --set valves.local_port=...
        The terminal clamps and slew-limits the setpoints itself (valves.max_pressure,
        valves.slew_limit, sent in CONFIG) and vents after valves.terminal_watchdog ms without a
        valid SETPOINT; the host sends SAFE after valves.host_watchdog s without setpoints.
     3. The stream alone, before any pressure: run this graph with no reference (nothing below
        sets one: every chamber stays vented, the controller's choice for a DOF without a
        reference) and check
          plexus topic echo hand/hub_health      (connected, frames growing, stale false)
          plexus topic echo hand/sensor_health   (all eleven present, CALIB_STAT rising)
          plexus topic echo hand/joint_angles    (each DOF moving as you bend it by hand)
     4. The mounting: the estimators' joint angles assume the simulated hand's boards (the
        palm's turned 90 deg about its z, the thumb's base 60 deg before its swivel). Measure
        yours with the hand open and flat (hand/joint_angles should then read about 0 but for
        the swivels) and set joint_angles.mounting_* and joint_angles.zero_angles_rad (--set,
        or a copy of this file). The feedforward (tracking_controller.xml) is the simulated
        hand's: fit yours with plexus_hand_fit on a recorded sweep (tools/hand_fit/README.md).

     Running it: plexus run configs/hand/hardware.xml --output-dir out/hand_hw
     Then give references while it runs, one DOF at a time at first, in rad:
          plexus topic pub hand/reference/ring_lower plexus::msg::Scalar '{value: 0.5}' -1
     (or all twelve on hand/reference, plexus::msg::HandJointAngles).
     Stopping: the interlock vents every chamber (hand/safe) when the joint-angle estimate or
     any sensor has been silent for 0.1 s (after 10 s of grace for the hub's start and the
     sensors' mode switch), latched until a rising edge of hand/fault_reset finds them all
     fresh:  plexus topic pub hand/fault_reset plexus::msg::Flag '{value: true}' -1
     (false first if it was true before). Ctrl-C ends the graph: the valve terminal's host side
     sends SAFE as it deactivates or when its setpoints stop (valves.host_watchdog), and the
     terminal vents by itself when the SETPOINTs stop (valves.terminal_watchdog).
     Each sensor's calibration offsets are kept in calibration/ (hub.calibration_dir, a path
     relative to where plexus runs), per UNIQUE_ID, and restored at the next start. Until a
     sensor has a saved profile its samples carry the chip's own CALIB_STAT, and the filters
     (min_calibration 2) refuse its accelerometer and magnetometer until it has been turned
     through six faces and a field in six octants: calibrate once, moving the hand slowly in all
     directions while sensor_health's CALIB_STAT reaches 0xFF (each profile is then saved); a
     chip on a restored profile is reported calibrated (sensor_hub/README.md, "Calibration").
     Without the hand: tests/cli/hand_hardware_test.cpp runs this graph against hand_hub_sim
     and hand_valve_sim. -->
<graph name="hand_hardware">
  <component name="hub" type="hand/SensorHub" rate="200">
    <param name="link" value="serial:/dev/ttyACM0?baud=2000000"/>
    <param name="mode" value="ndof"/>
    <param name="rate" value="100"/>
    <param name="calibration_dir" value="calibration"/>
    <output port="health" topic="hand/hub_health"/>
    <output port="sensor_health" topic="hand/sensor_health"/>
    <output port="imu_palm" topic="hand/imu/palm"/>
    <output port="imu_thumb_base" topic="hand/imu/thumb_base"/>
    <output port="imu_thumb_lower" topic="hand/imu/thumb_lower"/>
    <output port="imu_index_lower" topic="hand/imu/index_lower"/>
    <output port="imu_index_upper" topic="hand/imu/index_upper"/>
    <output port="imu_middle_lower" topic="hand/imu/middle_lower"/>
    <output port="imu_middle_upper" topic="hand/imu/middle_upper"/>
    <output port="imu_ring_lower" topic="hand/imu/ring_lower"/>
    <output port="imu_ring_upper" topic="hand/imu/ring_upper"/>
    <output port="imu_little_lower" topic="hand/imu/little_lower"/>
    <output port="imu_little_upper" topic="hand/imu/little_upper"/>
    <output port="orientation_palm" topic="hand/bno_fusion/palm"/>
    <output port="orientation_thumb_base" topic="hand/bno_fusion/thumb_base"/>
    <output port="orientation_thumb_lower" topic="hand/bno_fusion/thumb_lower"/>
    <output port="orientation_index_lower" topic="hand/bno_fusion/index_lower"/>
    <output port="orientation_index_upper" topic="hand/bno_fusion/index_upper"/>
    <output port="orientation_middle_lower" topic="hand/bno_fusion/middle_lower"/>
    <output port="orientation_middle_upper" topic="hand/bno_fusion/middle_upper"/>
    <output port="orientation_ring_lower" topic="hand/bno_fusion/ring_lower"/>
    <output port="orientation_ring_upper" topic="hand/bno_fusion/ring_upper"/>
    <output port="orientation_little_lower" topic="hand/bno_fusion/little_lower"/>
    <output port="orientation_little_upper" topic="hand/bno_fusion/little_upper"/>
  </component>
  <!-- The hub reads its eleven sensors one after another, the palm first, and stamps each
       with its own read time (PROTOCOL.md, dt_us): one frame's stamps follow the palm's by up to
       frame_span_s. hand_hub_sim (and a hub that keeps 100 Hz at 0.8 ms a read) reads the last
       8 ms after the palm; the estimators then take a frame as the samples within
       max_stamp_skew_s (5 ms, half the 10 ms period) of its middle, palm + 4 ms: every sample
       belongs to one frame (plugins/orientation/README.md, "FingerMekf", "Time"). For another
       hub: frame_span_s = its HUB_STATUS cycle_us less one read, max_stamp_skew_s = half its
       period (the Mega sketch at about 25 Hz: 0.036 and 0.02). -->
  <include file="estimators.xml">
    <set param="thumb_mekf.frame_span_s" value="0.008"/>
    <set param="index_mekf.frame_span_s" value="0.008"/>
    <set param="middle_mekf.frame_span_s" value="0.008"/>
    <set param="ring_mekf.frame_span_s" value="0.008"/>
    <set param="little_mekf.frame_span_s" value="0.008"/>
    <set param="joint_angles.frame_span_s" value="0.008"/>
  </include>
  <include file="safety.xml">
    <set param="interlock.startup_grace" value="10"/>
  </include>
  <include file="tracking_controller.xml"/>
  <component name="valves" type="hand/ValveTerminal" rate="200">
    <param name="address" value="192.168.4.34"/>
    <param name="port" value="7777"/>
    <param name="local_port" value="7776"/>
    <input port="setpoints" topic="hand/setpoints"/>
    <output port="measured" topic="hand/pressures"/>
    <output port="state" topic="hand/valve_state"/>
    <output port="health" topic="hand/valve_health"/>
  </component>
  <component name="recorder" type="std/CsvRecorder" rate="100">
    <param name="directory" value="recording"/>
    <input port="in" topic="hand/joint_angles"/>
    <input port="in" topic="hand/setpoints"/>
    <input port="in" topic="hand/pressures"/>
    <input port="in" topic="hand/safe"/>
  </component>
</graph>
