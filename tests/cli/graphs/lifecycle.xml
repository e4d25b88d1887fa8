<!-- Three probes in a chain a -> b -> c, declared out of order: the host must configure and
     activate them in data order (a, b, c) and shut them down in reverse (c, b, a). -->
<graph name="lifecycle">
  <component name="c" type="test/LifecycleProbe">
    <input port="in" topic="b_out"/>
    <output port="out" topic="c_out"/>
  </component>
  <component name="a" type="test/LifecycleProbe">
    <output port="out" topic="a_out"/>
  </component>
  <component name="b" type="test/LifecycleProbe">
    <input port="in" topic="a_out"/>
    <output port="out" topic="b_out"/>
  </component>
</graph>
