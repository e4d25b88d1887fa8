<!-- three_drives_sim.xml with an interlock: a std/Watchdog that trips on any sample of the three
     drives' fault topics and quick-stops all three through their quick_stop inputs
     (canopen_demo/quick_stop). On the cable neck one motor stopping while the other two go on
     pulling would bend the spring against a stopped cable; so one drive's fault stops them all.
     The operator's fault reset (a rising edge of canopen_demo/fault_reset) clears the interlock
     and the drives in the same tick: the watchdog steps first (its output feeds the drives), so
     the drives see quick_stop false with the reset's edge. They then wait in Switched on for a
     new enable.
     Run: plexus run configs/canopen/three_drives_interlocked.xml --sim --duration 10
     Tested by interlock.test.xml. -->
<graph name="canopen_three_drives_interlocked">
  <include file="three_drives_sim.xml"/>

  <component name="interlock" type="std/Watchdog" rate="100">
    <input port="trip" topic="drive1/faults"/>
    <input port="trip" topic="drive2/faults"/>
    <input port="trip" topic="drive3/faults"/>
    <input port="reset" topic="canopen_demo/fault_reset"/>
    <output port="tripped" topic="canopen_demo/quick_stop"/>
  </component>
</graph>
