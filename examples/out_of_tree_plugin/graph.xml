<!-- The example plugin in a graph: a heater switched on after 1 s, the thermal mass it heats, and
     a CSV recorder of the plugin's own type (its columns come from the plugin's IDL).
     Run: PLEXUS_PLUGIN_PATH=build/plugins <prefix>/bin/plexus run graph.xml --sim --duration 60 -->
<graph name="thermal">
  <component name="heater" type="std/SignalSource" rate="10">
    <param name="waveform" value="step"/>
    <param name="amplitude" value="40.0"/>
    <param name="start_time" value="1.0"/>
    <output port="y" topic="heater_power"/>
  </component>
  <component name="body" type="example/ThermalMass" rate="10">
    <param name="ambient" value="21.5"/>
    <input port="power" topic="heater_power"/>
    <output port="temperature" topic="body_temperature"/>
  </component>
  <component name="recorder" type="std/CsvRecorder" rate="10">
    <param name="directory" value="."/>
    <input port="in" topic="body_temperature"/>
  </component>
</graph>
