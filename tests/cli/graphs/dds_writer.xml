<!-- One half of a graph split across two processes: writes a sine on "signal". -->
<graph name="dds_writer" domain="67">
  <topic name="signal" reliability="reliable" depth="16"/>
  <component name="source" type="std/SignalSource" rate="200">
    <param name="waveform" value="sine"/>
    <param name="amplitude" value="2.0"/>
    <param name="frequency" value="1.0"/>
    <output port="y" topic="signal"/>
  </component>
</graph>
