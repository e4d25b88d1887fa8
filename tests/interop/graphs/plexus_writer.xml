<!-- Plexus -> Cyclone DDS: writes a step on "signal" for cyclone_peer to read. The step (from
     -1.25 to 3.25 at 3 s) gives two known values, both exact in binary; the samples before it
     reach the peer only once the host's writer has matched the peer's reader, which a graph does
     not wait for, so the step leaves 3 s of the host's clock for that. -->
<graph name="interop_writer">
  <topic name="signal" reliability="reliable" depth="16"/>
  <component name="source" type="std/SignalSource" rate="200">
    <param name="waveform" value="step"/>
    <param name="offset" value="-1.25"/>
    <param name="amplitude" value="4.5"/>
    <param name="start_time" value="3.0"/>
    <output port="y" topic="signal"/>
  </component>
</graph>
