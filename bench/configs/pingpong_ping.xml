<!-- Process A of the DDS ping-pong (docs/performance.md, item b): pings at 1 kHz on bench/ping,
     round trips of the pongs that come back on bench/pong. bench/run.sh sets count, warmup and
     output with set overrides and runs it with domain 202. -->
<graph name="bench_ping">
  <topic name="bench/ping" reliability="reliable" depth="1"/>
  <topic name="bench/pong" reliability="reliable" depth="1"/>

  <component name="ping" type="bench/Ping" rate="1000">
    <param name="count" value="24000"/>
    <output port="out" topic="bench/ping"/>
  </component>

  <component name="stats" type="bench/RoundTripStats">
    <param name="warmup" value="1000"/>
    <param name="count" value="20000"/>
    <param name="label" value="plexus_dds"/>
    <input port="in" topic="bench/pong"/>
  </component>
</graph>
