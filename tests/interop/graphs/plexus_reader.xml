<!-- Cyclone DDS -> Plexus: "signal" has no writer here, so the host reads it over DDS, where
     cyclone_peer writes it; a gain runs on each arrival, and the recorder writes both topics. -->
<graph name="interop_reader">
  <topic name="signal" reliability="reliable" depth="64"/>
  <topic name="scaled" depth="64"/>
  <component name="scale" type="std/Gain">
    <param name="gain" value="10.0"/>
    <input port="u" topic="signal"/>
    <output port="y" topic="scaled"/>
  </component>
  <component name="recorder" type="std/CsvRecorder" rate="50">
    <param name="directory" value="received"/>
    <input port="in" topic="signal"/>
    <input port="in" topic="scaled"/>
  </component>
</graph>
