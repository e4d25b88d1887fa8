<graph name="invalid">
  <component name="controller" type="std/Pd" rate="100">
    <param name="kp" value="2.0"/>
  </component>
  <component name="plant" type="std/FirstOrderPlant" rate="1000">
    <param name="time_constant" value="-1"/>
    <input port="u" topic="command"/>
    <output port="y" topic="plant_output"/>
  </component>
</graph>
