<!-- Process B of the DDS ping-pong (docs/performance.md, item b): every ping that arrives on
     bench/ping is written back on bench/pong. -->
<graph name="bench_echo">
  <topic name="bench/ping" reliability="reliable" depth="1"/>
  <topic name="bench/pong" reliability="reliable" depth="1"/>

  <component name="echo" type="bench/Echo">
    <input port="in" topic="bench/ping"/>
    <output port="out" topic="bench/pong"/>
  </component>
</graph>
