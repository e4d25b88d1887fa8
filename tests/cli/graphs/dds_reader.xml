<!-- The other half: "signal" has no writer here, so the host reads it over DDS; a gain runs on
     each arrival, and the recorder writes both topics. -->
<graph name="dds_reader">
  <topic name="signal" reliability="reliable" depth="64"/>
  <topic name="scaled" depth="64"/>
  <component name="scale" type="std/Gain">
    <param name="gain" value="10.0"/>
    <input port="u" topic="signal"/>
    <output port="y" topic="scaled"/>
  </component>
  <component name="recorder" type="std/CsvRecorder" rate="50">
    <input port="in" topic="signal"/>
    <input port="in" topic="scaled"/>
  </component>
</graph>
