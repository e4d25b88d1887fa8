<!-- The simulated hand in open loop (hand/SimulatedHand, plugins/hand/simulated_hand/README.md):
     a step of 0.5 bar at 0.5 s on the upper middle phalanx's chamber, every other chamber at 0,
     the hand in the paper's placement 1 (flat, back up; hand.placement: palm_down, upright,
     on_edge). Every sensor's IMU sample and true orientation at 100 Hz, the true joint angles
     and the measured pressures at 1 kHz (plant.xml, the hand every simulated graph includes).
     Run: plexus run configs/hand/simulated_hand.xml --sim --duration 5 --output-dir out/hand
     Tested by simulated_hand.test.xml. -->
<graph name="hand_simulated_hand">
  <component name="middle_upper_setpoint" type="std/SignalSource" rate="1000">
    <param name="waveform" value="step"/>
    <param name="amplitude" value="50000"/>
    <param name="start_time" value="0.5"/>
    <output port="y" topic="hand/setpoint/middle_upper"/>
  </component>
  <include file="plant.xml"/>
</graph>
